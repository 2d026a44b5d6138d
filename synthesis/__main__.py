"""``python -m synthesis``.

Once the command has returned, every object still alive is moved out of the
garbage collector's reach (:func:`gc.freeze`): the interpreter's shutdown then
skips its last collections over sympy's, scipy's and matplotlib's module
objects (a tenth to a fifth of a second of CPU per run), and the process ends
as before.  Nothing is written there: the command has closed its files, and
the standard streams and :mod:`atexit` handlers are flushed and run as usual.
"""

import gc
import sys

from .cli import main

status = main()
gc.freeze()
sys.exit(status)
