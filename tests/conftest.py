"""Test-session settings shared by every test file.

Vehicle descriptions that are not compiled into ``linveh/_generated.py`` (a user's file, the
shipped ``three_axle_truck``) are derived on first use and cached in the user cache folder
(:mod:`linveh.vehicles.derive`). The suite must not write into the user's own cache: unless
``LINVEH_CACHE_DIR`` is already set, each test process gets its own temporary cache folder,
removed at exit.
"""

import atexit
import os
import shutil
import tempfile


def pytest_configure(config):
    if not os.environ.get("LINVEH_CACHE_DIR"):
        folder = tempfile.mkdtemp(prefix="linveh-test-cache-")
        os.environ["LINVEH_CACHE_DIR"] = folder
        atexit.register(shutil.rmtree, folder, ignore_errors=True)
