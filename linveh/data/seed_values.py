"""Reference values printed in the seed, NASA CR-1399 (1969), with their source.

One module holds every number of the seed that linveh reproduces, so that the
tests and the report read the same values. Each table is a dict; keys are
documented at each table. Values are as printed (after the obvious OCR reading
noted in comments); no value here is computed by linveh.

Units: profile statistics and C in ft; accelerations in g (bounce, wheel) and
rad/s² (pitch, roll); frequencies in Hz (the seed's "cps").
"""

#: Table A-1: number of points per trace, (surface, lane) -> (length_ft, spacing_in, n_points).
TABLE_A1 = {
    ("hard", "left"): (400.0, 15.0, 321),
    ("hard", "trailer"): (400.0, 15.0, 321),
    ("hard", "right"): (400.0, 15.0, 321),
    ("hard", "center"): (400.0, 5.0, 961),
    ("soft", "left"): (300.0, 15.0, 241),
    ("soft", "center"): (300.0, 5.0, 721),
    ("soft", "right"): (300.0, 15.0, 241),
}

#: Table A-2 (soft centre lane, 5 in spacing): lambda_m -> (lambda_ft, rms_ft, aa_ft, ratio, C_ft).
#: Row 5 m: the OCR prints ".   389"; the RMS is .1389 (Table A-4, soft centre lane).
TABLE_A2 = {
    1: (3.2808, 0.0818, 0.0583, 1.40, 0.000413),
    2: (6.5617, 0.1015, 0.0719, 1.41, 0.000318),
    3: (9.8425, 0.1165, 0.0817, 1.43, 0.000279),
    4: (13.1234, 0.1288, 0.0898, 1.43, 0.000256),
    5: (16.4040, 0.1389, 0.0961, 1.45, 0.000238),
    6: (19.6850, 0.1461, 0.1007, 1.45, 0.000220),
    7: (22.9659, 0.1520, 0.1049, 1.45, 0.000204),
    8: (26.2467, 0.1570, 0.1089, 1.44, 0.000190),
    9: (29.5276, 0.1612, 0.1126, 1.43, 0.000178),
    10: (32.8084, 0.1650, 0.1163, 1.42, 0.000168),
}

#: Table A-4, rows in printed order. Each row: dict with surface, lane, section
#: ("full" | "center300" | "every3rd" | "every3rd" of soft), spacing_in, n_points,
#: rms_ft, aa_ft, ratio, C_ft.  ``decimate`` = 3 for the "every 3rd point" rows.
TABLE_A4 = [
    dict(surface="hard", lane="left", trim_ft=0.0, decimate=1, spacing_in=15, n_points=321,
         rms_ft=0.1105, aa_ft=0.0544, ratio=2.03, C_ft=0.000151),
    dict(surface="hard", lane="trailer", trim_ft=0.0, decimate=1, spacing_in=15, n_points=321,
         rms_ft=0.1100, aa_ft=0.0546, ratio=2.01, C_ft=0.000149),
    dict(surface="hard", lane="right", trim_ft=0.0, decimate=1, spacing_in=15, n_points=321,
         rms_ft=0.1050, aa_ft=0.0571, ratio=1.84, C_ft=0.000136),
    dict(surface="hard", lane="center", trim_ft=0.0, decimate=1, spacing_in=5, n_points=961,
         rms_ft=0.1074, aa_ft=0.0545, ratio=1.97, C_ft=0.000143),
    dict(surface="hard", lane="center", trim_ft=0.0, decimate=3, spacing_in=15, n_points=320,
         rms_ft=0.1073, aa_ft=0.0543, ratio=1.98, C_ft=0.000142),
    dict(surface="hard", lane="left", trim_ft=50.0, decimate=1, spacing_in=15, n_points=240,
         rms_ft=0.0315, aa_ft=0.0252, ratio=1.25, C_ft=0.000012),
    dict(surface="hard", lane="trailer", trim_ft=50.0, decimate=1, spacing_in=15, n_points=240,
         rms_ft=0.0317, aa_ft=0.0265, ratio=1.20, C_ft=0.000012),
    dict(surface="hard", lane="right", trim_ft=50.0, decimate=1, spacing_in=15, n_points=240,
         rms_ft=0.0394, aa_ft=0.0299, ratio=1.32, C_ft=0.000019),
    dict(surface="hard", lane="center", trim_ft=50.0, decimate=1, spacing_in=5, n_points=720,
         rms_ft=0.0349, aa_ft=0.0278, ratio=1.26, C_ft=0.000015),
    dict(surface="soft", lane="left", trim_ft=0.0, decimate=1, spacing_in=15, n_points=241,
         rms_ft=0.1402, aa_ft=0.0911, ratio=1.54, C_ft=0.000243),
    dict(surface="soft", lane="center", trim_ft=0.0, decimate=1, spacing_in=5, n_points=721,
         rms_ft=0.1389, aa_ft=0.0961, ratio=1.45, C_ft=0.000238),
    dict(surface="soft", lane="right", trim_ft=0.0, decimate=1, spacing_in=15, n_points=241,
         rms_ft=0.1317, aa_ft=0.0880, ratio=1.50, C_ft=0.000214),
    dict(surface="soft", lane="center", trim_ft=0.0, decimate=3, spacing_in=15, n_points=240,
         rms_ft=0.1338, aa_ft=0.0924, ratio=1.45, C_ft=0.000221),
]

#: Table 1 (lambda = 5 m): surface -> lane -> C_ft. "hard_center300" is the
#: seed's "Center Portion of Hard Surface". The seed's Table 1 assigns the
#: centre-portion values to lanes differently from Table A-4 (Table 1: left .000019,
#: centre .000012, right .000012; Table A-4: left .000012, trailer .000012,
#: right .000019): the seed is not self-consistent here.
TABLE_1 = {
    "soft": {"left": 0.000243, "center": 0.000238, "right": 0.000214, "average": 0.000232},
    "hard": {"left": 0.000151, "center": 0.000149, "right": 0.000136, "average": 0.000145},
    "hard_center300": {"left": 0.000019, "center": 0.000012, "right": 0.000012, "average": 0.000014},
}

#: Table A-5: correlation coefficients between profile lanes. The OCR lost the
#: row labels; rows are read as (left-T, right-T, left-right), T the trailer lane:
#: the adjacent pairs first, the outer (left-right) pair, least correlated, last.
#: The seed's own normalized co-spectra (Tables A-14/A-15, columns CO-LR, CO-LT,
#: CO-RT; digitized in linveh/data/cross_spectra) support this order: averaged
#: below 0.05 cycle/ft, where the detrended variance lies, they rank LT > RT > LR
#: on both courses (soft .877/.701/.532, hard .876/.728/.726 -- on the hard course
#: RT exceeds LR by only .002, and including the .0500 row reverses the two).
#: surface -> list of 3.
TABLE_A5 = {"hard": [0.798, 0.788, 0.574], "soft": [0.390, 0.350, 0.285]}

#: Table A-6: left-right correlation -> (normalized roll, normalized bounce).
TABLE_A6 = {+1: (0.0, 1.414), 0: (1.0, 1.0), -1: (1.414, 0.0)}

#: Table 2 / B-3 soil parameters: vehicle -> dict (units in keys).
TABLE_2 = {
    "truck": dict(effective_mass_lb_s2_in=0.0106, damping_lb_s_in=37.0,
                  consolidation_lb_in=1000.0, recovery_lb_in=39680.0),
    "trailer": dict(effective_mass_lb_s2_in=0.0073, damping_lb_s_in=29.0,
                    consolidation_lb_in=715.0, recovery_lb_in=35000.0),
}
TABLE_B3 = dict(rho_lb_s2_ft4=3.1, poisson=0.4, E_max_lb_ft2=1.0e6, E_min_lb_ft2=0.4e6,
                b0=5.9, c1=1.6, area_trailer_ft2=0.21, area_truck_ft2=0.27)

#: Table B-2: trailer hub sinkage data. load_lb -> (mean H_in, tire deflection_in, Z_in).
TABLE_B2 = {280: (0.795, 0.38, 0.415), 582: (1.26, 0.56, 0.70), 883: (1.831, 0.76, 1.071),
            1185: (2.582, 0.95, 1.632), 1486: (3.213, 1.14, 2.073)}

#: Table D-1 (M37 model data), names as in linveh's truck parameter set.
TABLE_D1 = dict(k_tire=1700.0, c_tire=0.35, k_susp_front=370.0, k_susp_rear=330.0,
                c_susp=7.0, m_body=13.30, I_pitch=38000.0, I_roll=5800.0,
                m_axle_front=1.825, m_axle_rear=1.56, I_axle_front=1250.0,
                I_axle_rear=1070.0, s_front=23.10, s_rear=27.40, a=63.30, b=48.70)

#: Table D-2: truck resonant frequencies, Hz ("approximate ... undamped uncoupled", ref. 23).
TABLE_D2 = {"body_bounce": 1.37, "body_pitch": 1.65, "body_roll": 1.83,
            "front_axle_bounce": 7.20, "rear_axle_bounce": 7.50,
            "front_axle_roll": 7.70, "rear_axle_roll": 8.30}

#: Table D-3: trailer model data.
TABLE_D3 = dict(m_body=1.63, m_wheel=0.363, k_susp=320.0, c_susp=16.0, k_tire=915.0, c_tire=0.9)

#: Table D-4: trailer resonant frequencies, Hz.
TABLE_D4 = {"sprung": 1.95, "unsprung": 8.50}

#: Run conditions of the seed: (surface, speed_mph) -> C_ft used by the linear model (Table D-5).
RUNS = [("soft", 3.0), ("hard", 3.0), ("hard", 6.0)]
C_LINEAR = {"soft": 0.000232, "hard": 0.000014}
#: Table E-3 prints C = .0000145 for the hard surface.
C_SIMULATION = {"soft": 0.000232, "hard": 0.0000145}

_CH_TRUCK = ("bounce", "pitch", "roll")
_CH_TRAILER = ("bounce", "pitch", "wheel")


def _rows(vals, chans):
    return {run: dict(zip(chans, v)) for run, v in zip(RUNS, vals)}


#: Table D-5 (= "Linear Model" rows of Table 4): vehicle -> (surface, speed) -> channel -> rms.
TABLE_D5 = {
    "truck": _rows([(0.139, 1.013, 2.344), (0.110, 0.254, 0.586), (0.137, 0.372, 0.880)], _CH_TRUCK),
    "trailer": _rows([(0.304, 0.656, 1.029), (0.077, 0.164, 0.257), (0.108, 0.230, 0.364)], _CH_TRAILER),
}

#: Table C-1 (= "Measured" rows of Table 4): field RMS from APD plots. None = N/A.
TABLE_C1 = {
    "truck": _rows([(0.062, 0.395, 0.428), (0.038, 0.262, 0.312), (0.080, 0.580, 0.520)], _CH_TRUCK),
    "trailer": _rows([(0.144, 0.206, 0.250), (0.064, 0.212, 0.064), (None, 0.638, 0.181)], _CH_TRAILER),
}

#: Table E-3 (random input, with soil on soft) = "Simulation" rows of Table 4.
TABLE_E3_RANDOM = {
    "truck": {("soft", 3.0): dict(bounce=0.132, pitch=1.004, roll=2.107),
              ("soft-nosoil", 3.0): dict(bounce=0.180, pitch=1.470, roll=3.049),
              ("hard", 3.0): dict(bounce=0.045, pitch=0.360, roll=0.772),
              ("hard", 6.0): dict(bounce=0.069, pitch=0.444, roll=1.135)},
    "trailer": {("soft", 3.0): dict(bounce=0.342, pitch=0.733, wheel=0.796),
                ("soft-nosoil", 3.0): dict(bounce=0.435, pitch=0.933, wheel=1.091),
                ("hard", 3.0): dict(bounce=0.109, pitch=0.235, wheel=0.274),
                ("hard", 6.0): dict(bounce=0.154, pitch=0.331, wheel=0.388)},
}
#: Table E-3 actual-profile rows (trailer only). Table 6 prints .274/.588/.315 for
#: the soft no-soil actual run where Table E-3 prints .273/.585/.309.
TABLE_E3_ACTUAL = {
    "trailer": {("soft", 3.0): dict(bounce=0.219, pitch=0.470, wheel=0.209),
                ("soft-nosoil", 3.0): dict(bounce=0.273, pitch=0.585, wheel=0.309),
                ("hard", 3.0): dict(bounce=0.058, pitch=0.122, wheel=0.055),
                ("hard", 6.0): dict(bounce=0.173, pitch=0.370, wheel=0.153)},
}
#: Table 5 prints the soft random wheel value as "706" where Tables 4 and E-3 give .796.
TABLE_5_NOTE = "Table 5 prints the soft/random wheel RMS as '706'; Tables 4 and E-3 give .796."

#: Table 3: measured truck wheel weights, lb (unloaded): tire -> lb (fl = left front, ...).
TABLE_3 = {"fl": 1690.0, "fr": 1650.0, "rl": 1380.0, "rr": 1250.0}
#: Section 3 text: unloaded trailer 279.5 lb on the tire and 13.5 lb at the hitch, plus 430 lb
#: of ballast placed over the tire patch; Appendix C: trailer G.V.W. 800 lb.
TRAILER_WEIGHTS = dict(unloaded_tire_lb=279.5, unloaded_hitch_lb=13.5, ballast_lb=430.0, gvw_lb=800.0)
#: Appendix D: effect of the truck-trailer coupling on the predicted values, "less than 1%".
COUPLING_EFFECT_MAX_FRACTION = 0.01

#: Section 5.2 (shake tests): trailer on one shaker, 90 inputs at four constant peak-to-peak
#: displacements starting at 0.5 cps, held at "the one g level" once reached; truck on four
#: shakers, right front and right rear wheel inputs at 0.1 g and 0.3 g peak to peak.
SHAKE_TESTS = dict(trailer_disp_pp_in=(0.1, 0.25, 0.5, 1.2), trailer_n_inputs=90,
                   trailer_f_start_hz=0.5, trailer_ceiling_g=1.0,
                   truck_accel_pp_g=(0.1, 0.3), truck_inputs=("rf", "rr"))
