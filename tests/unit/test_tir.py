"""The .tir parser: the shipped PAC2002 file reads, units convert to SI, bad files give one-line errors."""
import math
from pathlib import Path
import re

import pytest

from nu_exudyn.errors import InputError
from nu_exudyn.params.tir import load_tir

TIR_PATH = Path(__file__).resolve().parents[2] / "vehicle" / "tyres" / "Sedan_Pac02Tire.tir"
TIR_TEXT = TIR_PATH.read_text()


def set_entries(text, **entries):
    """``text`` with ``KEY = value`` lines replaced (value written as given); an absent key is added
    to the section named by ``_section=`` (default LONGITUDINAL_COEFFICIENTS)."""
    section = entries.pop("_section", "LONGITUDINAL_COEFFICIENTS")
    for key, value in entries.items():
        line = f"{key:<25s}= {value}"
        pattern = re.compile(rf"^{key}\s*=.*$", re.MULTILINE)
        if pattern.search(text):
            text = pattern.sub(line, text)
        else:
            text = text.replace(f"[{section}]\n", f"[{section}]\n{line}\n", 1)
    return text


def write_tir(tmp_path, text, name="t.tir"):
    path = tmp_path / name
    path.write_text(text)
    return path


def assert_edit_fails(tmp_path, edit, key, read):
    """``read`` of the file ``edit(TIR_TEXT)`` raises a one-line InputError naming the file and ``key``."""
    text = edit(TIR_TEXT)
    assert text != TIR_TEXT
    path = write_tir(tmp_path, text)
    with pytest.raises(InputError) as err:
        read(path)
    msg = str(err.value)
    assert "\n" not in msg and str(path) in msg and key in msg


def test_shipped_file_reads_with_its_sections_strings_and_table():
    tir = load_tir(TIR_PATH)
    assert tir.number("FNOMIN") == 4850.0
    assert tir.number("UNLOADED_RADIUS") == 0.344
    assert tir.number("PKY1") == -21.92
    assert tir.number("PEX4") == pytest.approx(-3.7604e-5, rel=1e-12)
    assert tir.string("PROPERTY_FILE_FORMAT") == "PAC2002"
    assert tir.string("TYRESIDE") == "LEFT"
    assert dict(tir.units) == {"LENGTH": "meter", "FORCE": "newton", "ANGLE": "radian", "MASS": "kg",
                               "TIME": "second"}
    assert "PKY1" in tir.sections["LATERAL_COEFFICIENTS"]
    assert "pky1" in tir and "RBX1" not in tir
    shape = tir.tables["SHAPE"]
    assert shape.columns == ("radial", "width") and len(shape.rows) == 4 and shape.rows[3] == (0.9, 1.0)
    # every `KEY = number` line of the file is read: count them independently
    n_numbers = len(re.findall(r"^\s*[A-Z0-9_]+\s*=\s*[-+0-9.]", TIR_TEXT, re.MULTILINE))
    assert len(tir.numbers) == n_numbers


def test_result_is_read_only():
    tir = load_tir(TIR_PATH)
    with pytest.raises(TypeError):
        tir.numbers["PKY1"] = 0.0
    with pytest.raises(AttributeError):
        tir.source_file = "x"


def test_units_section_converts_dimensional_entries_to_si(tmp_path):
    text = set_entries(TIR_TEXT, LENGTH="'mm'", FORCE="'kN'", ANGLE="'deg'", MASS="'gram'", TIME="'ms'",
                       UNLOADED_RADIUS="344", FNOMIN="4.85", VERTICAL_STIFFNESS="0.2808352941",
                       VERTICAL_DAMPING="2", ALPMAX="90", CAMMIN="-15", MBELT="5400", LONGVL="16.6")
    tir = load_tir(write_tir(tmp_path, text))
    assert tir.number("UNLOADED_RADIUS") == pytest.approx(0.344, rel=1e-12)
    assert tir.number("FNOMIN") == pytest.approx(4850.0, rel=1e-12)
    assert tir.number("VERTICAL_STIFFNESS") == pytest.approx(280835.2941, rel=1e-12)   # kN/mm -> N/m
    assert tir.number("VERTICAL_DAMPING") == pytest.approx(2000.0, rel=1e-12)          # kN ms/mm -> N s/m
    assert tir.number("ALPMAX") == pytest.approx(math.pi / 2, rel=1e-12)
    assert tir.number("CAMMIN") == pytest.approx(-15 * math.pi / 180, rel=1e-12)
    assert tir.number("MBELT") == pytest.approx(5.4, rel=1e-12)
    assert tir.number("LONGVL") == pytest.approx(16.6, rel=1e-12)                      # mm/ms = m/s
    assert tir.number("PKY1") == -21.92          # Magic Formula coefficients are dimensionless
    assert tir.number("ASPECT_RATIO") == 0.4


def test_fortran_exponents_and_trailing_comments(tmp_path):
    text = set_entries(TIR_TEXT, PKX1="2.2303D+01 ! fortran style", PKX2="0.48896$no space")
    tir = load_tir(write_tir(tmp_path, text))
    assert tir.number("PKX1") == pytest.approx(22.303) and tir.number("PKX2") == 0.48896


def test_number_and_string_lookups_check_presence_and_type():
    tir = load_tir(TIR_PATH)
    assert tir.number("RBX1", 12.0) == 12.0
    for call, key in [(lambda: tir.number("RBX1"), "RBX1"),
                      (lambda: tir.number("TYRESIDE"), "TYRESIDE"),
                      (lambda: tir.string("FNOMIN"), "FNOMIN"),
                      (lambda: tir.string("NO_SUCH_ENTRY"), "NO_SUCH_ENTRY")]:
        with pytest.raises(InputError) as err:
            call()
        msg = str(err.value)
        assert "\n" not in msg and str(TIR_PATH) in msg and key in msg


@pytest.mark.parametrize("edit, key", [
    (lambda s: s.replace("PKY1                     = -21.92", "PKY1 -21.92"), "line"),
    (lambda s: s.replace("PKY1                     = -21.92", "PKY1 = -21.92 oops"), "PKY1"),
    (lambda s: s.replace("PKY1                     = -21.92", "PKY1 = -21.9.2"), "PKY1"),
    (lambda s: s.replace("PKY1                     = -21.92", "PKY1 = nan"), "PKY1"),
    (lambda s: s.replace("PKY1                     = -21.92", "PKY1 = -inf"), "PKY1"),
    (lambda s: s.replace("PKY1                     = -21.92", "PKY1 = 1e999"), "PKY1"),
    (lambda s: s.replace("PKY1                     = -21.92", "PKY1 = "), "PKY1"),
    (lambda s: s.replace("PKY2                     = 2.0012", "PKY1 = 2.0012"), "PKY1"),
    (lambda s: s.replace("[SCALING_COEFFICIENTS]", "[LATERAL_COEFFICIENTS]"), "LATERAL_COEFFICIENTS"),
    (lambda s: s.replace("TYRESIDE                 = 'LEFT'", "TYRESIDE = 'LEFT"), "TYRESIDE"),
    (lambda s: "FNOMIN = 4850\n" + s, "line 1"),
    (lambda s: s.replace("[UNITS]", "[UNITZ]"), "UNITS"),
    (lambda s: s.replace("MASS                     ='kg'", ""), "MASS"),
    (lambda s: s.replace("LENGTH                   ='meter'", "LENGTH = 'furlong'"), "LENGTH"),
    (lambda s: s.replace("LENGTH                   ='meter'", "LENGTH = 1.0"), "LENGTH"),
    (lambda s: s.replace(" 0.9    1.0", " 0.9    1.0   7.0"), "line"),
    (lambda s: s.replace(" 1.0    0.4", " 1.0    x"), "line"),
    (lambda s: s.replace("{radial width}", "{radial width"), "line"),
])
def test_bad_files_give_one_line_errors_naming_file_and_key(tmp_path, edit, key):
    assert_edit_fails(tmp_path, edit, key, load_tir)


def test_missing_and_binary_files(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_tir(tmp_path / "none.tir")
    path = tmp_path / "bin.tir"
    path.write_bytes(b"\xff\xfe\x00[UNITS]")
    with pytest.raises(InputError, match="not a readable text file"):
        load_tir(path)
