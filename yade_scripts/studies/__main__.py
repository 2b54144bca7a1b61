"""``python -m yade_scripts.studies [--part coarse|seed] ...``: run a study (see :mod:`.bowdoin`)."""
import os
import sys

# one BLAS thread unless the environment asks for more (before numpy loads OpenBLAS), as the hidem command does:
# see yade_scripts.app.cli
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from .bowdoin import main  # noqa: E402

sys.exit(main())
