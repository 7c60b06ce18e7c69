"""Saving is atomic: a failure midway leaves the old file intact and no temporary file behind."""

from __future__ import annotations

import os
import stat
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
