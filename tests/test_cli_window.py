"""The command line around the window: no display, the help text, and validate's warnings."""

import os
import subprocess
import sys

import pytest

SMALL_TARGET = """\
version: 1
name: Too many for one small target
world: {width: 40, height: 30}
robots:
  - {group: grid, count: 31, area: [2, 2, 14, 28]}
targets:
  - {id: t1, position: [34, 15], radius: 1}
"""


def robpath(*args, env=None, timeout=120):
    return subprocess.run([sys.executable, "-m", "robpath", *args], check=False, capture_output=True, text=True,
                          env=env, timeout=timeout)


@pytest.mark.skipif(sys.platform in ("win32", "darwin"), reason="X11/Wayland displays only")
@pytest.mark.parametrize("args", [(), ("gui",)])
def test_without_a_display_the_window_says_so_in_one_line_and_exits_2(args):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    done = robpath(*args, env=env)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "no display" in lines[0]
    assert "QT_QPA_PLATFORM=offscreen" in lines[0] and "--screenshot" in lines[0] and "robpath run" in lines[0]
    assert "xcb" not in done.stderr


def test_help_says_that_plain_robpath_opens_the_editor():
    done = robpath("--help")
    assert done.returncode == 0
    assert "Plain 'robpath'" in " ".join(done.stdout.split()) and "opens the editor" in done.stdout


def test_validate_warns_about_a_target_too_small_for_its_robots_and_still_exits_0(tmp_path):
    path = tmp_path / "small_target.yaml"
    path.write_text(SMALL_TARGET)
    done = robpath("validate", str(path))
    assert done.returncode == 0 and done.stdout.strip() == f"{path}: ok"
    (warning,) = done.stderr.strip().splitlines()
    assert warning.startswith(f"{path}:7: targets[0].radius: warning: ")
    assert "31 are sent to it" in warning
    roomy = tmp_path / "roomy.yaml"
    roomy.write_text(SMALL_TARGET.replace("radius: 1}", "radius: 6}"))
    done = robpath("validate", str(roomy))
    assert done.returncode == 0 and done.stderr == ""
