"""The one error type of arena's uses: what went wrong and where, in one line.

``arena``'s command line prints an :class:`ArenaError` as one line on stderr and exits 1,
or 2 for a :class:`UsageError` (a command or option used wrongly, as argparse does).
The simulator's own :class:`arena.sim.birds.LevelError` (a malformed level) and a
model file's :class:`arena.bots.modelfile.ModelFileError` are reported the same way.

>>> str(UsageError("--ray-address needs --backend ray"))
'--ray-address needs --backend ray'
>>> issubclass(UsageError, ArenaError) and issubclass(ArenaError, ValueError)
True
"""

from __future__ import annotations


class ArenaError(ValueError):
    """A failure the user can act on; the message names the file, option or record at fault."""


class UsageError(ArenaError):
    """A command or option used wrongly (the command line exits 2)."""
