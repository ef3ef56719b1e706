"""Makes `import zdepth` work for `python3 -m pytest python/tests` from any folder, without
PYTHONPATH: pytest puts python/tests on sys.path (rootdir-less 'prepend' import mode), not
python/, so the package's folder is added here."""

import sys
from pathlib import Path

PYTHON_DIR = Path(__file__).resolve().parents[1]
if str(PYTHON_DIR) not in sys.path:
    sys.path.insert(0, str(PYTHON_DIR))
