"""Saving is atomic: a failure midway leaves the old file intact and no temporary file behind."""

from __future__ import annotations

import os
import stat
import time
from pathlib import Path

import pytest

from robpath.errors import RobpathError
from robpath.io import atomic, load_scenario, parse_scenario, save_scenario
from robpath.io.atomic import atomic_write_text

OLD = "version: 1\nname: old\nworld: {width: 10, height: 10}\n"
NEW = parse_scenario("version: 1\nname: new\nworld: {width: 20, height: 20}\n")


@pytest.fixture
def existing(tmp_path: Path) -> Path:
    path = tmp_path / "scenario.yaml"
    path.write_text(OLD, encoding="utf-8")
    return path


def test_save_replaces_the_file(existing: Path):
    save_scenario(NEW, existing)
    assert load_scenario(existing) == NEW
    assert os.listdir(existing.parent) == ["scenario.yaml"]


def test_save_creates_a_new_file_readable_like_any_other(tmp_path: Path):
    path = tmp_path / "fresh.yaml"
    save_scenario(NEW, path)
    assert load_scenario(path) == NEW
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


def test_save_keeps_the_permissions_of_the_old_file(existing: Path):
    existing.chmod(0o640)
    save_scenario(NEW, existing)
    assert stat.S_IMODE(existing.stat().st_mode) == 0o640


class Boom(Exception):
    pass


@pytest.mark.parametrize("step", ["fsync", "replace"])
def test_a_failure_midway_leaves_the_old_file_and_no_temporary(existing: Path, monkeypatch, step):
    def fail(*args, **kwargs):
        raise Boom(step)

    monkeypatch.setattr(atomic.os, step, fail)
    with pytest.raises(Boom):
        save_scenario(NEW, existing)
    monkeypatch.undo()
    assert existing.read_text(encoding="utf-8") == OLD
    assert os.listdir(existing.parent) == ["scenario.yaml"]


def test_a_failure_while_writing_leaves_the_old_file(existing: Path, monkeypatch):
    real = atomic.tempfile.NamedTemporaryFile

    def half_writing(*args, **kwargs):
        handle = real(*args, **kwargs)
        original_write = handle.write

        def write(text):
            original_write(text[: len(text) // 2])
            raise Boom("disk full")

        handle.write = write
        return handle

    monkeypatch.setattr(atomic.tempfile, "NamedTemporaryFile", half_writing)
    with pytest.raises(Boom):
        atomic_write_text(existing, "version: 1\n" * 1000)
    assert existing.read_text(encoding="utf-8") == OLD
    assert os.listdir(existing.parent) == ["scenario.yaml"]


def test_an_unwritable_folder_is_a_robpath_error(tmp_path: Path):
    with pytest.raises(RobpathError, match="cannot save the scenario"):
        save_scenario(NEW, tmp_path / "no-such-folder" / "scenario.yaml")


def test_binary_content_is_written_atomically_too(existing: Path):
    atomic.atomic_write(existing, lambda handle: handle.write(b"\x00\x01binary"), binary=True)
    assert existing.read_bytes() == b"\x00\x01binary"
    assert os.listdir(existing.parent) == ["scenario.yaml"]


# ------------------------------------------------------------------ what a kill, root, links and modes leave
def test_stale_temporaries_of_a_killed_save_are_removed_and_only_those(existing: Path):
    folder = existing.parent
    old = time.time() - 2 * atomic.STALE_AFTER
    stale = folder / ".scenario.yaml.k3x_9q2z.tmp"            # what NamedTemporaryFile made for a killed save
    fresh = folder / ".scenario.yaml.a1b2c3d4.tmp"            # a save running now in another process
    other = folder / ".other.yaml.k3x_9q2z.tmp"               # another file's
    lookalike = folder / ".scenario.yaml.backup.tmp"          # not a name our saves make
    for path in (stale, fresh, other, lookalike):
        path.write_text("half a scenario")
    for path in (stale, other, lookalike):
        os.utime(path, (old, old))
    save_scenario(NEW, existing)
    assert sorted(os.listdir(folder)) == sorted(p.name for p in (existing, fresh, other, lookalike))


@pytest.mark.skipif(os.geteuid() != 0, reason="giving a file to another user needs root")
def test_saving_as_root_keeps_the_owner_and_mode_of_a_users_file(existing: Path):
    os.chown(existing, 12345, 23456)
    existing.chmod(0o604)
    save_scenario(NEW, existing)
    info = existing.stat()
    assert (info.st_uid, info.st_gid, stat.S_IMODE(info.st_mode)) == (12345, 23456, 0o604)
    assert load_scenario(existing) == NEW


def test_a_symlink_is_saved_through_to_its_target(existing: Path, tmp_path: Path):
    elsewhere = tmp_path / "real"
    elsewhere.mkdir()
    target = elsewhere / "target.yaml"
    target.write_text(OLD)
    link = existing.parent / "link.yaml"
    link.symlink_to(target)
    save_scenario(NEW, link)
    assert link.is_symlink() and os.readlink(link) == str(target)       # before: a regular file replaced it
    assert load_scenario(target) == NEW and sorted(os.listdir(elsewhere)) == ["target.yaml"]


def test_a_read_only_file_is_refused_and_left_as_it_is(existing: Path):
    existing.chmod(0o444)
    with pytest.raises(RobpathError, match="cannot save the scenario: the file is read-only"):
        save_scenario(NEW, existing)                  # before: overwritten without a word (as root, always)
    assert existing.read_text() == OLD and os.listdir(existing.parent) == ["scenario.yaml"]


def test_output_problems_are_named_before_writing(tmp_path: Path):
    assert atomic.output_problem(tmp_path / "new.json") == ""
    assert "does not exist" in atomic.output_problem(tmp_path / "missing" / "r.json")
    assert "is a folder" in atomic.output_problem(tmp_path)
    (tmp_path / "plain").write_text("")
    assert "is not a folder" in atomic.output_problem(tmp_path / "plain" / "r.json")
