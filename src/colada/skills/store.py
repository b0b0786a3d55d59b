"""Crash-safe commits of several library files at once, with a journal.

A commit writes every new file as `<file>.new` (fsynced), then `manifest.pending.json` naming
them, then renames each `.new` over its file, and finally renames the pending manifest over
`manifest.json`. Recovery on open: a pending manifest whose files all verify is rolled forward;
anything else (a crash before the pending manifest was complete) is rolled back by deleting the
`.new` files, leaving the previous library exactly as it was. kill -9 at any point is safe.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from colada.errors import IntegrityError, LibraryError
from colada.io import fsync_dir, sha256_file, write_bytes_atomic, write_json_atomic

MANIFEST = "manifest.json"
PENDING = "manifest.pending.json"
NEW = ".new"


def manifest_checksum(manifest: Mapping[str, Any]) -> str:
    body = {k: v for k, v in manifest.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def commit(root: Path, files: Mapping[str, bytes], manifest: dict[str, Any]) -> None:
    """Atomically replace `files` (paths relative to `root`) and the manifest."""
    for rel, data in files.items():
        write_bytes_atomic(root / (rel + NEW), data)
    manifest = dict(manifest)
    manifest["checksum"] = manifest_checksum(manifest)
    write_json_atomic(root / PENDING, {"journal": sorted(files), "manifest": manifest})
    _roll_forward(root, sorted(files))


def _roll_forward(root: Path, journal: list[str]) -> None:
    folders = set()
    for rel in journal:
        new = root / (rel + NEW)
        if new.exists():
            os.replace(new, root / rel)
            folders.add((root / rel).parent)
    for folder in folders:
        fsync_dir(folder)
    pending = json.loads((root / PENDING).read_text())
    write_json_atomic(root / MANIFEST, pending["manifest"])
    (root / PENDING).unlink()
    fsync_dir(root)


def recover(root: Path) -> str | None:
    """Finish or undo an interrupted commit. Returns "forward", "back" or None."""
    pending_path = root / PENDING
    outcome = None
    if pending_path.exists():
        try:
            pending = json.loads(pending_path.read_text())
            journal = list(pending["journal"])
            files = _manifest_files(pending["manifest"])
            complete = all(
                (
                    (root / (rel + NEW)).exists()
                    and sha256_file(root / (rel + NEW)) == files.get(rel)
                )
                or ((root / rel).exists() and sha256_file(root / rel) == files.get(rel))
                for rel in journal
            )
        except (ValueError, KeyError, TypeError, OSError):
            complete = False
        if complete:
            _roll_forward(root, journal)
            return "forward"
        pending_path.unlink()
        outcome = "back"
    for stray in root.rglob("*" + NEW):
        stray.unlink()
        outcome = outcome or "back"
    return outcome


def _manifest_files(manifest: Mapping[str, Any]) -> dict[str, str]:
    out = {manifest["base"]["file"]: manifest["base"]["sha256"]}
    for skill in manifest.get("skills", []):
        for key in ("adapter", "stats"):
            entry = skill.get(key)
            if entry:
                out[entry["file"]] = entry["sha256"]
    return out


def read_manifest(root: Path) -> dict[str, Any]:
    path = root / MANIFEST
    if not path.exists():
        raise LibraryError(f"{root}: not a skill library (no {MANIFEST})")
    try:
        manifest = json.loads(path.read_text())
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise IntegrityError(
            f"{path}: corrupt JSON ({e.__class__.__name__} at byte {getattr(e, 'pos', '?')})"
        ) from None
    if not isinstance(manifest, dict) or manifest.get("checksum") != manifest_checksum(manifest):
        raise IntegrityError(
            f"{path}: checksum mismatch (the manifest was corrupted or edited by hand)"
        )
    return manifest


def verify_files(root: Path, manifest: Mapping[str, Any]) -> None:
    """Check every file the manifest names against its sha256."""
    try:
        files = _manifest_files(manifest)
    except (KeyError, TypeError):
        raise LibraryError(f"{root / MANIFEST}: lacks file entries (base/skills)") from None
    for rel, digest in files.items():
        path = root / rel
        if not path.exists():
            raise IntegrityError(f"{path}: missing (the manifest lists it)")
        if sha256_file(path) != digest:
            raise IntegrityError(f"{path}: sha256 mismatch (file corrupted or replaced)")
