"""A study's folder: claimed by the hash of what its runs compute, so that the rows of two specs never mix; the one
path of every study (sweep, compare, tune)."""

import hashlib
from collections.abc import Iterable
from pathlib import Path

from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.validation import InputError


def content_hash(parts: Iterable[str]) -> str:
    """16 hex digits of what a study's runs compute (its expanded scenarios, and what else decides them): a
    folder holding another study's rows is refused by it."""
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.encode())
    return digest.hexdigest()[:16]


def claim_folder(folder: Path, spec_file: str, digest: str, spec_text: str, kind: str) -> None:
    """Make ``folder`` a study's, writing its spec as ``spec_file`` under a first line ``# spec hash DIGEST``;
    InputError when it holds another study's (another hash), so that rows of two specs never mix."""
    existing = Path(folder) / spec_file
    if existing.is_file():
        text = existing.read_text()
        first = text.splitlines()[0] if text else ""
        if first != f"# spec hash {digest}":
            raise InputError(f"{folder} holds another {kind} ({first.removeprefix('# ').strip() or 'no hash'}); "
                             f"this spec has hash {digest}: use another --out")
    Path(folder).mkdir(parents=True, exist_ok=True)
    write_text_atomic(existing, f"# spec hash {digest}\n" + spec_text)
