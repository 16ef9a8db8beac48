"""GENERATED FILE - do not edit by hand.

Written by ``python -m symbolic.generate`` from the sympy derivations in
``symbolic/`` (truck.py, trailer.py, coupled.py, elements.py). Regenerate with
``python -m symbolic.generate`` from the repository root; ``--check`` verifies
that this file is up to date (``tests/test_symbolic.py`` runs it).

Each function takes ``p``, a mapping of parameter names to floats (linveh units:
in, lb, s, rad), and returns the model matrices as numpy arrays. No sympy here.
"""

import numpy as np


def truck(p):
    """Matrices of the 'truck' model (generated; parameters: I_axle_front, I_axle_rear, I_pitch, I_roll, a, b, c_susp_front, c_susp_rear, c_tire, g, k_susp_front, k_susp_rear, k_tire, m_axle_front, m_axle_rear, m_body, s_front, s_rear, tire_half_track)."""
    I_axle_front = float(p["I_axle_front"])
    I_axle_rear = float(p["I_axle_rear"])
    I_pitch = float(p["I_pitch"])
    I_roll = float(p["I_roll"])
    a = float(p["a"])
    b = float(p["b"])
    c_susp_front = float(p["c_susp_front"])
    c_susp_rear = float(p["c_susp_rear"])
    c_tire = float(p["c_tire"])
    g = float(p["g"])
    k_susp_front = float(p["k_susp_front"])
    k_susp_rear = float(p["k_susp_rear"])
    k_tire = float(p["k_tire"])
    m_axle_front = float(p["m_axle_front"])
    m_axle_rear = float(p["m_axle_rear"])
    m_body = float(p["m_body"])
    s_front = float(p["s_front"])
    s_rear = float(p["s_rear"])
    tire_half_track = float(p["tire_half_track"])
    out = {}
    out['dofs'] = ('z_b', 'theta_b', 'phi_b', 'z_f', 'phi_f', 'z_r', 'phi_r')
    out['dof_units'] = ('in', 'rad', 'rad', 'in', 'rad', 'in', 'rad')
    out['susp'] = ('fl', 'fr', 'rl', 'rr')
    out['tires'] = ('fl', 'fr', 'rl', 'rr')
    out['parameters'] = ('I_axle_front', 'I_axle_rear', 'I_pitch', 'I_roll', 'a', 'b', 'c_susp_front', 'c_susp_rear', 'c_tire', 'g', 'k_susp_front', 'k_susp_rear', 'k_tire', 'm_axle_front', 'm_axle_rear', 'm_body', 's_front', 's_rear', 'tire_half_track')
    out['M'] = np.array([
        [m_body, 0, 0, 0, 0, 0, 0],
        [0, I_pitch, 0, 0, 0, 0, 0],
        [0, 0, I_roll, 0, 0, 0, 0],
        [0, 0, 0, m_axle_front, 0, 0, 0],
        [0, 0, 0, 0, I_axle_front, 0, 0],
        [0, 0, 0, 0, 0, m_axle_rear, 0],
        [0, 0, 0, 0, 0, 0, I_axle_rear]], dtype=float)
    out['K'] = np.array([
        [2*(k_susp_front + k_susp_rear), 2*(a*k_susp_front - b*k_susp_rear), 0, -2*k_susp_front, 0, -2*k_susp_rear, 0],
        [2*(a*k_susp_front - b*k_susp_rear), 2*(a**2*k_susp_front + b**2*k_susp_rear), 0, -2*a*k_susp_front, 0, 2*b*k_susp_rear, 0],
        [0, 0, 2*(k_susp_front*s_front**2 + k_susp_rear*s_rear**2), 0, -2*k_susp_front*s_front**2, 0, -2*k_susp_rear*s_rear**2],
        [-2*k_susp_front, -2*a*k_susp_front, 0, 2*(k_susp_front + k_tire), 0, 0, 0],
        [0, 0, -2*k_susp_front*s_front**2, 0, 2*(k_susp_front*s_front**2 + k_tire*tire_half_track**2), 0, 0],
        [-2*k_susp_rear, 2*b*k_susp_rear, 0, 0, 0, 2*(k_susp_rear + k_tire), 0],
        [0, 0, -2*k_susp_rear*s_rear**2, 0, 0, 0, 2*(k_susp_rear*s_rear**2 + k_tire*tire_half_track**2)]], dtype=float)
    out['C'] = np.array([
        [2*(c_susp_front + c_susp_rear), 2*(a*c_susp_front - b*c_susp_rear), 0, -2*c_susp_front, 0, -2*c_susp_rear, 0],
        [2*(a*c_susp_front - b*c_susp_rear), 2*(a**2*c_susp_front + b**2*c_susp_rear), 0, -2*a*c_susp_front, 0, 2*b*c_susp_rear, 0],
        [0, 0, 2*(c_susp_front*s_front**2 + c_susp_rear*s_rear**2), 0, -2*c_susp_front*s_front**2, 0, -2*c_susp_rear*s_rear**2],
        [-2*c_susp_front, -2*a*c_susp_front, 0, 2*(c_susp_front + c_tire), 0, 0, 0],
        [0, 0, -2*c_susp_front*s_front**2, 0, 2*(c_susp_front*s_front**2 + c_tire*tire_half_track**2), 0, 0],
        [-2*c_susp_rear, 2*b*c_susp_rear, 0, 0, 0, 2*(c_susp_rear + c_tire), 0],
        [0, 0, -2*c_susp_rear*s_rear**2, 0, 0, 0, 2*(c_susp_rear*s_rear**2 + c_tire*tire_half_track**2)]], dtype=float)
    out['S'] = np.array([
        [-1, -a, -s_front, 1, s_front, 0, 0],
        [-1, -a, s_front, 1, -s_front, 0, 0],
        [-1, b, -s_rear, 0, 0, 1, s_rear],
        [-1, b, s_rear, 0, 0, 1, -s_rear]], dtype=float)
    out['T'] = np.array([
        [0, 0, 0, 1, tire_half_track, 0, 0],
        [0, 0, 0, 1, -tire_half_track, 0, 0],
        [0, 0, 0, 0, 0, 1, tire_half_track],
        [0, 0, 0, 0, 0, 1, -tire_half_track]], dtype=float)
    out['Bk'] = np.array([
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [k_tire, k_tire, 0, 0],
        [k_tire*tire_half_track, -k_tire*tire_half_track, 0, 0],
        [0, 0, k_tire, k_tire],
        [0, 0, k_tire*tire_half_track, -k_tire*tire_half_track]], dtype=float)
    out['Bc'] = np.array([
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [c_tire, c_tire, 0, 0],
        [c_tire*tire_half_track, -c_tire*tire_half_track, 0, 0],
        [0, 0, c_tire, c_tire],
        [0, 0, c_tire*tire_half_track, -c_tire*tire_half_track]], dtype=float)
    out['Fg'] = np.array([-g*m_body, 0, 0, -g*m_axle_front, 0, -g*m_axle_rear, 0], dtype=float)
    out['k_susp'] = np.array([k_susp_front, k_susp_front, k_susp_rear, k_susp_rear], dtype=float)
    out['c_susp'] = np.array([c_susp_front, c_susp_front, c_susp_rear, c_susp_rear], dtype=float)
    out['k_tire'] = np.array([k_tire, k_tire, k_tire, k_tire], dtype=float)
    out['c_tire'] = np.array([c_tire, c_tire, c_tire, c_tire], dtype=float)
    out['tire_x_in'] = np.array([0, 0, a + b, a + b], dtype=float)
    out['tire_y_in'] = np.array([tire_half_track, -tire_half_track, tire_half_track, -tire_half_track], dtype=float)
    out['outputs'] = {
        'bounce': (np.array([1, 0, 0, 0, 0, 0, 0], dtype=float), 'g', 1/g),
        'pitch': (np.array([0, 1, 0, 0, 0, 0, 0], dtype=float), 'rad/s^2', 1),
        'roll': (np.array([0, 0, 1, 0, 0, 0, 0], dtype=float), 'rad/s^2', 1),
    }
    return out



def trailer(p):
    """Matrices of the 'trailer' model (generated; parameters: I_body, c_susp, c_tire, g, hitch_arm, k_susp, k_tire, m_body, m_wheel)."""
    I_body = float(p["I_body"])
    c_susp = float(p["c_susp"])
    c_tire = float(p["c_tire"])
    g = float(p["g"])
    hitch_arm = float(p["hitch_arm"])
    k_susp = float(p["k_susp"])
    k_tire = float(p["k_tire"])
    m_body = float(p["m_body"])
    m_wheel = float(p["m_wheel"])
    out = {}
    out['dofs'] = ('z_b', 'z_w')
    out['dof_units'] = ('in', 'in')
    out['susp'] = ('susp',)
    out['tires'] = ('tire',)
    out['parameters'] = ('I_body', 'c_susp', 'c_tire', 'g', 'hitch_arm', 'k_susp', 'k_tire', 'm_body', 'm_wheel')
    out['M'] = np.array([
        [I_body/hitch_arm**2 + m_body, 0],
        [0, m_wheel]], dtype=float)
    out['K'] = np.array([
        [k_susp, -k_susp],
        [-k_susp, k_susp + k_tire]], dtype=float)
    out['C'] = np.array([
        [c_susp, -c_susp],
        [-c_susp, c_susp + c_tire]], dtype=float)
    out['S'] = np.array([
        [-1, 1]], dtype=float)
    out['T'] = np.array([
        [0, 1]], dtype=float)
    out['Bk'] = np.array([
        [0],
        [k_tire]], dtype=float)
    out['Bc'] = np.array([
        [0],
        [c_tire]], dtype=float)
    out['Fg'] = np.array([-g*m_body, -g*m_wheel], dtype=float)
    out['k_susp'] = np.array([k_susp], dtype=float)
    out['c_susp'] = np.array([c_susp], dtype=float)
    out['k_tire'] = np.array([k_tire], dtype=float)
    out['c_tire'] = np.array([c_tire], dtype=float)
    out['tire_x_in'] = np.array([0], dtype=float)
    out['tire_y_in'] = np.array([0], dtype=float)
    out['outputs'] = {
        'bounce': (np.array([1, 0], dtype=float), 'g', 1/g),
        'pitch': (np.array([1, 0], dtype=float), 'rad/s^2', 1/hitch_arm),
        'wheel': (np.array([0, 1], dtype=float), 'g', 1/g),
    }
    return out



def truck_trailer(p):
    """Matrices of the 'truck_trailer' model (generated; parameters: I_axle_front, I_axle_rear, I_pitch, I_roll, a, b, c_susp_front, c_susp_rear, c_tire, g, hitch_behind_rear_axle, k_susp_front, k_susp_rear, k_tire, m_axle_front, m_axle_rear, m_body, s_front, s_rear, tire_half_track, trailer_I_body, trailer_c_susp, trailer_c_tire, trailer_hitch_arm, trailer_k_susp, trailer_k_tire, trailer_m_body, trailer_m_wheel)."""
    I_axle_front = float(p["I_axle_front"])
    I_axle_rear = float(p["I_axle_rear"])
    I_pitch = float(p["I_pitch"])
    I_roll = float(p["I_roll"])
    a = float(p["a"])
    b = float(p["b"])
    c_susp_front = float(p["c_susp_front"])
    c_susp_rear = float(p["c_susp_rear"])
    c_tire = float(p["c_tire"])
    g = float(p["g"])
    hitch_behind_rear_axle = float(p["hitch_behind_rear_axle"])
    k_susp_front = float(p["k_susp_front"])
    k_susp_rear = float(p["k_susp_rear"])
    k_tire = float(p["k_tire"])
    m_axle_front = float(p["m_axle_front"])
    m_axle_rear = float(p["m_axle_rear"])
    m_body = float(p["m_body"])
    s_front = float(p["s_front"])
    s_rear = float(p["s_rear"])
    tire_half_track = float(p["tire_half_track"])
    trailer_I_body = float(p["trailer_I_body"])
    trailer_c_susp = float(p["trailer_c_susp"])
    trailer_c_tire = float(p["trailer_c_tire"])
    trailer_hitch_arm = float(p["trailer_hitch_arm"])
    trailer_k_susp = float(p["trailer_k_susp"])
    trailer_k_tire = float(p["trailer_k_tire"])
    trailer_m_body = float(p["trailer_m_body"])
    trailer_m_wheel = float(p["trailer_m_wheel"])
    out = {}
    out['dofs'] = ('z_b', 'theta_b', 'phi_b', 'z_f', 'phi_f', 'z_r', 'phi_r', 'z_tb', 'z_tw')
    out['dof_units'] = ('in', 'rad', 'rad', 'in', 'rad', 'in', 'rad', 'in', 'in')
    out['susp'] = ('fl', 'fr', 'rl', 'rr', 'trailer_susp')
    out['tires'] = ('fl', 'fr', 'rl', 'rr', 'trailer')
    out['parameters'] = ('I_axle_front', 'I_axle_rear', 'I_pitch', 'I_roll', 'a', 'b', 'c_susp_front', 'c_susp_rear', 'c_tire', 'g', 'hitch_behind_rear_axle', 'k_susp_front', 'k_susp_rear', 'k_tire', 'm_axle_front', 'm_axle_rear', 'm_body', 's_front', 's_rear', 'tire_half_track', 'trailer_I_body', 'trailer_c_susp', 'trailer_c_tire', 'trailer_hitch_arm', 'trailer_k_susp', 'trailer_k_tire', 'trailer_m_body', 'trailer_m_wheel')
    out['M'] = np.array([
        [m_body + trailer_I_body/trailer_hitch_arm**2, -trailer_I_body*(b + hitch_behind_rear_axle)/trailer_hitch_arm**2, 0, 0, 0, 0, 0, -trailer_I_body/trailer_hitch_arm**2, 0],
        [-trailer_I_body*(b + hitch_behind_rear_axle)/trailer_hitch_arm**2, I_pitch + b**2*trailer_I_body/trailer_hitch_arm**2 + 2*b*hitch_behind_rear_axle*trailer_I_body/trailer_hitch_arm**2 + hitch_behind_rear_axle**2*trailer_I_body/trailer_hitch_arm**2, 0, 0, 0, 0, 0, trailer_I_body*(b + hitch_behind_rear_axle)/trailer_hitch_arm**2, 0],
        [0, 0, I_roll, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, m_axle_front, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, I_axle_front, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, m_axle_rear, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, I_axle_rear, 0, 0],
        [-trailer_I_body/trailer_hitch_arm**2, trailer_I_body*(b + hitch_behind_rear_axle)/trailer_hitch_arm**2, 0, 0, 0, 0, 0, trailer_I_body/trailer_hitch_arm**2 + trailer_m_body, 0],
        [0, 0, 0, 0, 0, 0, 0, 0, trailer_m_wheel]], dtype=float)
    out['K'] = np.array([
        [2*(k_susp_front + k_susp_rear), 2*(a*k_susp_front - b*k_susp_rear), 0, -2*k_susp_front, 0, -2*k_susp_rear, 0, 0, 0],
        [2*(a*k_susp_front - b*k_susp_rear), 2*(a**2*k_susp_front + b**2*k_susp_rear), 0, -2*a*k_susp_front, 0, 2*b*k_susp_rear, 0, 0, 0],
        [0, 0, 2*(k_susp_front*s_front**2 + k_susp_rear*s_rear**2), 0, -2*k_susp_front*s_front**2, 0, -2*k_susp_rear*s_rear**2, 0, 0],
        [-2*k_susp_front, -2*a*k_susp_front, 0, 2*(k_susp_front + k_tire), 0, 0, 0, 0, 0],
        [0, 0, -2*k_susp_front*s_front**2, 0, 2*(k_susp_front*s_front**2 + k_tire*tire_half_track**2), 0, 0, 0, 0],
        [-2*k_susp_rear, 2*b*k_susp_rear, 0, 0, 0, 2*(k_susp_rear + k_tire), 0, 0, 0],
        [0, 0, -2*k_susp_rear*s_rear**2, 0, 0, 0, 2*(k_susp_rear*s_rear**2 + k_tire*tire_half_track**2), 0, 0],
        [0, 0, 0, 0, 0, 0, 0, trailer_k_susp, -trailer_k_susp],
        [0, 0, 0, 0, 0, 0, 0, -trailer_k_susp, trailer_k_susp + trailer_k_tire]], dtype=float)
    out['C'] = np.array([
        [2*(c_susp_front + c_susp_rear), 2*(a*c_susp_front - b*c_susp_rear), 0, -2*c_susp_front, 0, -2*c_susp_rear, 0, 0, 0],
        [2*(a*c_susp_front - b*c_susp_rear), 2*(a**2*c_susp_front + b**2*c_susp_rear), 0, -2*a*c_susp_front, 0, 2*b*c_susp_rear, 0, 0, 0],
        [0, 0, 2*(c_susp_front*s_front**2 + c_susp_rear*s_rear**2), 0, -2*c_susp_front*s_front**2, 0, -2*c_susp_rear*s_rear**2, 0, 0],
        [-2*c_susp_front, -2*a*c_susp_front, 0, 2*(c_susp_front + c_tire), 0, 0, 0, 0, 0],
        [0, 0, -2*c_susp_front*s_front**2, 0, 2*(c_susp_front*s_front**2 + c_tire*tire_half_track**2), 0, 0, 0, 0],
        [-2*c_susp_rear, 2*b*c_susp_rear, 0, 0, 0, 2*(c_susp_rear + c_tire), 0, 0, 0],
        [0, 0, -2*c_susp_rear*s_rear**2, 0, 0, 0, 2*(c_susp_rear*s_rear**2 + c_tire*tire_half_track**2), 0, 0],
        [0, 0, 0, 0, 0, 0, 0, trailer_c_susp, -trailer_c_susp],
        [0, 0, 0, 0, 0, 0, 0, -trailer_c_susp, trailer_c_susp + trailer_c_tire]], dtype=float)
    out['S'] = np.array([
        [-1, -a, -s_front, 1, s_front, 0, 0, 0, 0],
        [-1, -a, s_front, 1, -s_front, 0, 0, 0, 0],
        [-1, b, -s_rear, 0, 0, 1, s_rear, 0, 0],
        [-1, b, s_rear, 0, 0, 1, -s_rear, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, -1, 1]], dtype=float)
    out['T'] = np.array([
        [0, 0, 0, 1, tire_half_track, 0, 0, 0, 0],
        [0, 0, 0, 1, -tire_half_track, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 1, tire_half_track, 0, 0],
        [0, 0, 0, 0, 0, 1, -tire_half_track, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, 0, 1]], dtype=float)
    out['Bk'] = np.array([
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0],
        [k_tire, k_tire, 0, 0, 0],
        [k_tire*tire_half_track, -k_tire*tire_half_track, 0, 0, 0],
        [0, 0, k_tire, k_tire, 0],
        [0, 0, k_tire*tire_half_track, -k_tire*tire_half_track, 0],
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, trailer_k_tire]], dtype=float)
    out['Bc'] = np.array([
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0],
        [c_tire, c_tire, 0, 0, 0],
        [c_tire*tire_half_track, -c_tire*tire_half_track, 0, 0, 0],
        [0, 0, c_tire, c_tire, 0],
        [0, 0, c_tire*tire_half_track, -c_tire*tire_half_track, 0],
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, trailer_c_tire]], dtype=float)
    out['Fg'] = np.array([-g*m_body, 0, 0, -g*m_axle_front, 0, -g*m_axle_rear, 0, -g*trailer_m_body, -g*trailer_m_wheel], dtype=float)
    out['k_susp'] = np.array([k_susp_front, k_susp_front, k_susp_rear, k_susp_rear, trailer_k_susp], dtype=float)
    out['c_susp'] = np.array([c_susp_front, c_susp_front, c_susp_rear, c_susp_rear, trailer_c_susp], dtype=float)
    out['k_tire'] = np.array([k_tire, k_tire, k_tire, k_tire, trailer_k_tire], dtype=float)
    out['c_tire'] = np.array([c_tire, c_tire, c_tire, c_tire, trailer_c_tire], dtype=float)
    out['tire_x_in'] = np.array([0, 0, a + b, a + b, a + b + hitch_behind_rear_axle + trailer_hitch_arm], dtype=float)
    out['tire_y_in'] = np.array([tire_half_track, -tire_half_track, tire_half_track, -tire_half_track, 0], dtype=float)
    out['outputs'] = {
        'truck_bounce': (np.array([1, 0, 0, 0, 0, 0, 0, 0, 0], dtype=float), 'g', 1/g),
        'truck_pitch': (np.array([0, 1, 0, 0, 0, 0, 0, 0, 0], dtype=float), 'rad/s^2', 1),
        'truck_roll': (np.array([0, 0, 1, 0, 0, 0, 0, 0, 0], dtype=float), 'rad/s^2', 1),
        'trailer_bounce': (np.array([0, 0, 0, 0, 0, 0, 0, 1, 0], dtype=float), 'g', 1/g),
        'trailer_pitch': (np.array([-1, b + hitch_behind_rear_axle, 0, 0, 0, 0, 0, 1, 0], dtype=float), 'rad/s^2', 1/trailer_hitch_arm),
        'trailer_wheel': (np.array([0, 0, 0, 0, 0, 0, 0, 0, 1], dtype=float), 'g', 1/g),
    }
    return out



VEHICLES = {"truck": truck, "trailer": trailer, "truck_trailer": truck_trailer}
