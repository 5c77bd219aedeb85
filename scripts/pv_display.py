"""Runs ParaView's pvbatch headless: a private Xvfb for the duration of a `with` block.

    with pv_display.private_display() as env:
        subprocess.run([pv_display.pvbatch(), script, ...], env=env)

Debian's ParaView renders through X only (no EGL/OSMesa build), so a private Xvfb is
started, also when DISPLAY is set (it may name a server that is gone, or someone's desktop
that should not be drawn on). -displayfd lets the server pick a free display and report it
once it accepts connections (xvfb-run -a races with other X servers starting on the
machine). -noreset: by default the server resets when its last client disconnects, and a
pvbatch connecting during that reset fails ("bad X server connection").
"""
import contextlib
import os
import shutil
import subprocess


def pvbatch():
    """pvbatch (or pvpython) on PATH, or None."""
    return shutil.which("pvbatch") or shutil.which("pvpython")


@contextlib.contextmanager
def private_display():
    """Yields a copy of os.environ whose DISPLAY is a private Xvfb (stopped on exit).
    Raises RuntimeError when there is no Xvfb (apt-get install xvfb; scripts/setup.sh)."""
    env = dict(os.environ)
    exe = shutil.which("Xvfb")
    if exe is None:
        raise RuntimeError("no Xvfb (apt-get install xvfb; scripts/setup.sh installs it)")
    read_end, write_end = os.pipe()
    xvfb = subprocess.Popen([exe, "-displayfd", str(write_end), "-screen", "0", "1024x768x24",
                             "-nolisten", "tcp", "-noreset"], pass_fds=(write_end,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    with os.fdopen(read_end) as f:
        display = f.readline().strip()
    if not display:
        xvfb.kill()
        raise RuntimeError("Xvfb did not start")
    env["DISPLAY"] = ":" + display
    try:
        yield env
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=30)
