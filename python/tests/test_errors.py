# SPDX-License-Identifier: GPL-3.0-or-later
"""Errors: one dcurves.Error subclass per library ErrorCode, carrying the
code, file, line, column and message, str(e) as the CLI prints them."""

import pickle

import pytest

import dcurves
from dcurves import _dcurves
from conftest import run_cli

BAD_XML = '<?xml version="1.0"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">\n' \
          '  <path d="M 0 0 L" \n</svg>\n'
BAD_PATH = ('<svg xmlns="http://www.w3.org/2000/svg" xmlns:dcv="urn:dcurves:diffusion-curves" '
            'width="10" height="10">\n'
            '<g>\n  <path dcv:id="a" d="M 0,0 C 1,1 2,2 3,x" dcv:left="0 #ff0000" dcv:right="0 #00ff00"/>\n'
            '</g></svg>\n')


def test_codes_match_the_library():
    names = _dcurves._error_code_names()
    assert {int(c): c.name for c in dcurves.ErrorCode} == {k: v.upper() for k, v in names.items()}
    classes = [dcurves.IoError, dcurves.ParseError, dcurves.InvalidError, dcurves.LimitError,
               dcurves.UnsupportedError, dcurves.ArgumentError, dcurves.InternalError,
               dcurves.OutOfMemoryError]
    assert sorted(int(c.code) for c in classes) == list(range(1, len(names)))
    for cls in classes:
        assert issubclass(cls, dcurves.Error)
        e = dcurves._errors._from_parts(int(cls.code), "f.svg", 3, 4, "bad")
        assert type(e) is cls and e.code == cls.code
    assert issubclass(dcurves.IoError, OSError)
    assert issubclass(dcurves.ArgumentError, ValueError)
    assert issubclass(dcurves.OutOfMemoryError, MemoryError)


@pytest.mark.parametrize("text,line,column,start", [
    (BAD_XML, 4, 1, "XML: "),
    (BAD_PATH, 3, 3, "attribute d: path data: expected a number"),
])
def test_parse_error_location_as_the_cli_reports(tmp_path, text, line, column, start):
    path = tmp_path / "bad.svg"
    path.write_text(text)
    with pytest.raises(dcurves.ParseError) as info:
        dcurves.load(path)
    e = info.value
    assert e.code == dcurves.ErrorCode.PARSE and e.code.name == "PARSE" and int(e.code) == 2
    assert (e.file, e.line, e.column) == (str(path), line, column)
    assert e.message.startswith(start)
    assert str(e) == f"{path}:{line}:{column}: error: {e.message}"
    cli = run_cli("validate", path, ok=False)
    assert cli.returncode != 0
    assert str(e) in cli.stderr
    # From memory the file is "<memory>".
    with pytest.raises(dcurves.ParseError) as info:
        dcurves.load(text.encode())
    assert (info.value.file, info.value.line, info.value.column) == ("<memory>", line, column)


def test_io_error(tmp_path):
    with pytest.raises(dcurves.IoError) as info:
        dcurves.load(tmp_path / "missing.svg")
    assert isinstance(info.value, OSError)
    assert info.value.file == str(tmp_path / "missing.svg")
    assert str(info.value).startswith(str(tmp_path / "missing.svg") + ": error: ")
    with pytest.raises(TypeError):
        dcurves.load(42)


def test_limit_and_invalid_and_argument():
    with pytest.raises(dcurves.LimitError):
        dcurves.Document(1e6, 10).render()
    with pytest.raises(dcurves.InvalidError):
        dcurves.Document(0, 10).render()
    with pytest.raises(dcurves.ArgumentError) as info:
        dcurves.Document(10, 10).render(renderer="nope")
    assert str(info.value) == "error: renderer must be 'multigrid', 'direct' or 'fem', not 'nope'"
    assert info.value.file == "" and info.value.line == 0


def test_exceptions_pickle():
    e = dcurves._errors._from_parts(2, "a.svg", 3, 4, "bad")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is dcurves.ParseError and str(back) == str(e) == "a.svg:3:4: error: bad"
