"""The float self-test (generated/c/heli3dof_f32_self_test.c): its golden vectors cover every
float function's nominal point and every status its header documents, it passes on the
host (gcc, clang, -O0 under ASan) and on the emulated Cortex-M4F, and it fails when a
function is wrong; the headers' version and ABI macros."""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
GEN = REPO / "generated" / "c"
SELF_TEST = (GEN / "heli3dof_f32_self_test.c").read_text()
MAIN = '#include <stdio.h>\n#include "heli3dof_f32.h"\nint {entry}(void) {{ int r = ' \
       'heli3dof_f32_self_test(); printf("SELF-TEST %d\\n", r); return r != 0; }}\n'


def _vectors() -> list[tuple[str, str]]:
    return re.findall(r"/\* vector \d+: (\w+), (\w+) ", SELF_TEST)


def _host(tmp: Path, gen: Path, cc: str, *flags: str) -> tuple[int, str]:
    src = tmp / "main.c"
    src.write_text(MAIN.format(entry="main"))
    exe = tmp / "self_test"
    subprocess.run([cc, "-std=c11", *flags, "-Wall", "-Wextra", "-Werror", f"-I{gen}", str(src),
                    *map(str, sorted(gen.glob("heli3dof_f32_*.c"))), "-lm", "-o", str(exe)],
                   check=True, capture_output=True, text=True)
    res = subprocess.run([str(exe)], capture_output=True, text=True)
    return res.returncode, res.stdout


def test_vectors_cover_every_function_and_documented_status():
    header = (GEN / "heli3dof_f32.h").read_text()
    found: dict[str, set[str]] = {}
    for fn, what in _vectors():
        found.setdefault(fn, set()).add(what)
    documented = re.findall(r"@return HELI3DOF_OK, or ([^\n]*)\.\n \*/\nint heli3dof_f32_(\w+)\(",
                            header)
    assert len(documented) >= 20
    for statuses, fn in documented:
        bits = {b.removeprefix("HELI3DOF_") for b in statuses.split(", ")}
        assert "nominal" in found.get(fn, set()), fn
        assert bits - {"E_NULL", "E_OVERFLOW", "E_NONFINITE"} <= found[fn], (fn, found[fn])


@pytest.mark.parametrize("cc, flags", [("gcc", ("-O2", "-Wconversion", "-Wdouble-promotion")),
                                       ("clang", ("-O2",)),
                                       ("gcc", ("-O0", "-DHELI3DOF_ALLOW_O0", "-fsanitize=address,undefined",
                                                "-fno-sanitize-recover=all"))])
def test_self_test_passes_on_the_host(cc, flags, tmp_path):
    if shutil.which(cc) is None:
        pytest.skip(f"{cc} not installed")
    assert _host(tmp_path, GEN, cc, *flags) == (0, "SELF-TEST 0\n")


def test_self_test_fails_on_a_wrong_constant(tmp_path):
    """A command generator whose 1/6 of RK4 reads 0.17: the self-test names the first
    reference_update vector (2k - 1 for vector k)."""
    gen = tmp_path / "c"
    shutil.copytree(GEN, gen)
    src = gen / "heli3dof_f32_reference_update.c"
    text = src.read_text()
    assert "0.16666667f" in text
    src.write_text(text.replace("0.16666667f", "0.17f"))
    code, out = _host(tmp_path, gen, "gcc", "-O2")
    k = next(i for i, (fn, _) in enumerate(_vectors(), 1) if fn == "reference_update")
    assert (code, out) == (1, f"SELF-TEST {2 * k - 1}\n")


def test_self_test_passes_on_the_emulated_cortex_m4f(tmp_path):
    gcc, qemu = shutil.which("arm-none-eabi-gcc"), shutil.which("qemu-system-arm")
    if not (gcc and qemu):
        pytest.skip("needs arm-none-eabi-gcc and qemu-system-arm")
    src = tmp_path / "main.c"
    src.write_text(MAIN.format(entry="pil_run"))
    elf = tmp_path / "self_test.elf"
    fw = REPO / "firmware"
    subprocess.run([gcc, "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16",
                    "-std=c11", "-O2", f"-I{GEN}", str(src), str(fw / "startup.c"),
                    *map(str, sorted(GEN.glob("heli3dof_f32_*.c"))), "-T", str(fw / "mps2_an386.ld"),
                    "--specs=rdimon.specs", "-nostartfiles", "-lm", "-o", str(elf)], check=True)
    res = subprocess.run(["timeout", "60", qemu, "-M", "mps2-an386", "-nographic", "-semihosting",
                          "-kernel", str(elf)], capture_output=True, text=True)
    assert "SELF-TEST 0" in res.stdout, res.stdout + res.stderr


def test_headers_carry_the_version_and_an_abi_checksum():
    from derive.emit.c_backend import _abi
    from heli3dof.cli import version

    for header, macro in (("heli3dof.h", "HELI3DOF"), ("heli3dof_f32.h", "HELI3DOF_F32")):
        text = (GEN / header).read_text()
        assert f'#define {macro}_VERSION "{version()}"' in text
        assert re.search(rf"#define {macro}_ABI \d+u", text)
    sig = [{"name": "f", "inputs": [{"size": 6}], "outputs": [{"size": 2}]}]
    wider = [{"name": "f", "inputs": [{"size": 7}], "outputs": [{"size": 2}]}]
    assert _abi(sig, [], {"OK": 0}) != _abi(wider, [], {"OK": 0})
