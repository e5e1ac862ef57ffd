"""Text in mesh files as users' tools write it: any encoding, BOMs, CRLF or CR line ends.

Keywords and numbers in OBJ, OFF, MTL and ASCII STL/PLY are ASCII, so only names and
comments can hold other bytes. Decoding here, before a parser sees the text, keeps one odd
byte (a Latin-1 comment) from failing the whole file, and means trimesh never falls back to
guessing the encoding with a package that is not installed.
"""

from __future__ import annotations

BOM = b"\xef\xbb\xbf"


def decode_text(data: bytes) -> str:
    """The text with '\\n' line ends and no BOM."""
    return _utf8_or_latin1(_newlines(data.removeprefix(BOM)))


def clean_bytes(data: bytes) -> bytes:
    """ASCII-compatible bytes with the BOM removed, '\\n' line ends and tabs as spaces."""
    return _newlines(data.removeprefix(BOM)).replace(b"\t", b" ")


def _newlines(data: bytes) -> bytes:
    """CRLF and CR line ends as LF (in UTF-8 and Latin-1 a CR byte is always a CR)."""
    return data.replace(b"\r\n", b"\n").replace(b"\r", b"\n") if b"\r" in data else data


def is_number(word: str | bytes) -> bool:
    """Whether a word of a mesh or material file reads as a number (as Python's float)."""
    try:
        float(word)
    except ValueError:
        return False
    return True


def decode_name(raw: bytes) -> str:
    """A name (material, object, file) from an ASCII-compatible file in any encoding."""
    return _utf8_or_latin1(raw).strip()


def _utf8_or_latin1(data: bytes) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        # Latin-1 maps every byte to a character: names may read oddly, numbers never do.
        return data.decode("latin-1")


def as_utf8(data: bytes) -> bytes:
    """The bytes re-encoded as clean UTF-8 text (for parsers that insist on UTF-8)."""
    return decode_text(data).encode("utf-8")
