"""``python3 -m zdepth.import``: the import CLI under the name issue 27 asks for.

`import` is a Python keyword, so ``import zdepth.import`` is a syntax error; but ``-m`` finds
and runs a module by its file (runpy), never through an import statement, so
``python3 -m zdepth.import`` works, and so does ``importlib.import_module("zdepth.import")``.
The code lives in zdepth.import_checkpoint (importable the ordinary way); this file only
runs its main(). Both names take the same flags:

    PYTHONPATH=python python3 -m zdepth.import --state_dict model.pt --config model.json \\
        --template RUN/checkpoints/latest.ckpt --out new.ckpt
"""

import sys

from .import_checkpoint import main

if __name__ == "__main__":
    sys.exit(main(prog="python3 -m zdepth.import"))
