"""SDK unit tests: no service, no network; every exchange goes through an httpx.MockTransport.

They test the SDK of this checkout: ``client/`` goes first on ``sys.path``, so a different
installed copy cannot shadow it (an editable install, ``pip install -e ./client``, is the same code).
"""

from __future__ import annotations

import sys
from pathlib import Path

CLIENT_DIR = Path(__file__).resolve().parents[1]
if str(CLIENT_DIR) not in sys.path:
    sys.path.insert(0, str(CLIENT_DIR))

import spinaxis_client  # noqa: E402

if not Path(spinaxis_client.__file__).resolve().is_relative_to(CLIENT_DIR):
    raise RuntimeError(
        f"spinaxis_client was imported from {spinaxis_client.__file__}, not from {CLIENT_DIR}; "
        "uninstall the other copy or install this one with `pip install -e ./client`"
    )
