"""Reading a study file's bytes: the checks that need no schema, so a bad path fails before the heavy imports.

Public names: ``MAX_FILE_BYTES``, ``read_study_bytes(path) -> tuple[bytes, str]`` (the bytes and their text).
"""

from __future__ import annotations

import os
from pathlib import Path

from robotol.errors import StudyFileError
from robotol.files import decode_text, read_bounded

MAX_FILE_BYTES = 16 * 2**20


def read_study_bytes(path: str | os.PathLike[str]) -> tuple[bytes, str]:
    """The study file's bytes and their UTF-8 text.

    Raises
    ------
    StudyFileError
        A directory, a missing or unreadable file, more than :data:`MAX_FILE_BYTES`, binary data or text that is
        not UTF-8; the one-line message names the file.
    """
    file = Path(path)
    origin = str(path)
    try:
        if file.is_dir():
            raise StudyFileError(f"{origin}: is a directory, expected a study file (.toml)")
        data = read_bounded(file, MAX_FILE_BYTES)
        if data is None:
            raise StudyFileError(
                f"{origin}: larger than {MAX_FILE_BYTES // 2**20} MiB, not a study file (a study file is a short TOML "
                "text)"
            )
    except OSError as error:
        reason = error.strerror or str(error)
        raise StudyFileError(f"{origin}: cannot read the study file: {reason}") from None
    try:
        text = decode_text(data, "a TOML study file")
    except ValueError as error:
        raise StudyFileError(f"{origin}: {error}") from None
    return data, text
