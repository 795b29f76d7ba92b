"""Writing a file so that nobody sees it half written and no planted link redirects the write (the
Python twin of include/rgbd_people_tracking/common/atomic_file.h):

    with atomic_output('NAME.tracks.txt') as stream:
        stream.write(text)

The text goes to a temporary file created beside the target by tempfile.mkstemp (O_CREAT | O_EXCL |
O_NOFOLLOW: an existing file or link at that name is never opened, another name is tried), is
fsync'ed, and is renamed over the target. A symbolic link, or anything but a regular file, at the
target's own name is refused (UnsafeTargetError, an OSError naming the path), not replaced: these
nodes often run as root, where a link planted in a shared directory could point at any file.
"""
import contextlib
import os
import stat
import tempfile
from pathlib import Path


class UnsafeTargetError(OSError):
    """The target exists and is a symbolic link or not a regular file."""


def check_target(path):
    """Raise UnsafeTargetError when `path` is a symbolic link or exists as anything but a regular file."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    if stat.S_ISLNK(mode):
        raise UnsafeTargetError(f'refusing to write {path}: it is a symbolic link (remove it or write elsewhere)')
    if not stat.S_ISREG(mode):
        raise UnsafeTargetError(f'refusing to write {path}: it exists and is not a regular file')


def _umask():
    """The process's umask, read without setting it (os.umask would change it for every thread a moment)."""
    with contextlib.suppress(OSError, ValueError):
        for line in Path('/proc/self/status').read_text().splitlines():
            if line.startswith('Umask:'):
                return int(line.split()[1], 8)
    return 0o022


@contextlib.contextmanager
def atomic_output(path, encoding='utf-8'):
    """A text stream whose contents replace `path` when the block ends without an exception (see above)."""
    path = Path(path)
    check_target(path)
    directory = path.parent if str(path.parent) else Path('.')
    fd, temporary = tempfile.mkstemp(dir=directory, prefix=f'.{path.name}.', suffix='.part')
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes it 0600; an ordinary new file gets 0666 less the umask
        with os.fdopen(fd, 'w', encoding=encoding) as stream:
            yield stream
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
    with contextlib.suppress(OSError):  # the rename itself survives a power cut once the directory is synced
        directory_fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY)
        try:
            os.fsync(directory_fd)
        finally:
            os.close(directory_fd)


def write_text_atomically(path, text, encoding='utf-8'):
    with atomic_output(path, encoding) as stream:
        stream.write(text)
