#!/usr/bin/env python3
"""Entry point of `yardstick train` (app/train_command.cc runs it with /usr/bin/python3)."""

import os
import sys

# No __pycache__ in the source tree (it is not in .gitignore).
sys.dont_write_bytecode = True

# OpenMP threads that spin while they wait lose 5x on a machine whose cores other jobs share
# (measured: 6 s instead of 1.2 s a step); must be set before torch loads libgomp.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from yardstick_train.train import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
