"""pinarm's safe xacro expansion: the same URDF as the xacro package on what robot descriptions
use, and a named error (never a command run, a file read outside the allowed folders, a hang) on
what an attacker would write."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pinarm
from pinarm.arm.load import _search_dirs
from pinarm.arm.robots import example_robot_data_share
from pinarm.arm.xacro_safe import expand_safely
from pinarm.errors import URDFError, XacroLimitError, XacroUnsafeError
from xacro_corpus import HEAD, canonical, write_corpus

xacro = pytest.importorskip("xacro")
from pinarm.arm.xacro_expand import expand_xacro  # noqa: E402


def both(path: Path, args: dict[str, str] | None = None, dirs: list[Path] | None = None) -> tuple:
    """(xacro's canonical URDF, pinarm's safe one) of ``path``."""
    _, packages = _search_dirs(path, dirs)
    truth = canonical(expand_xacro(path, args or {}, packages))
    _, packages = _search_dirs(path, dirs)
    return truth, canonical(expand_safely(path, args or {}, packages))


def test_every_feature_file_expands_as_xacro_expands_it(tmp_path: Path) -> None:
    """Properties (lazy, math), macros (defaults, blocks, forwarding, recursion), conditionals,
    args, element/attribute/call, block properties, $$ escapes, includes with ns, $(find) and
    load_yaml: the safe expansion's URDF is xacro's, element for element."""
    files = write_corpus(tmp_path)
    for path in files:
        truth, safe = both(path, dirs=[tmp_path])
        assert safe == truth, path.name


def test_installed_xacro_files_that_xacro_expands_expand_the_same() -> None:
    """Every .xacro file of the installed robot packages that xacro itself expands gives the same
    URDF in safe mode (the count is in the note: example-robot-data ships 2, xacro expands 1)."""
    share = example_robot_data_share()
    if share is None:
        pytest.skip("example-robot-data's share folder is not installed")
    expanded = 0
    for path in sorted(share.rglob("*.xacro")):
        _, packages = _search_dirs(path, None)
        try:
            truth = canonical(expand_xacro(path, {}, packages))
        except URDFError:
            continue  # broken upstream (an include that does not exist)
        _, packages = _search_dirs(path, None)
        assert canonical(expand_safely(path, {}, packages)) == truth, path
        expanded += 1
    assert expanded >= 1


def test_args_env_and_an_unknown_arg(tmp_path: Path) -> None:
    """$(arg) takes xacro_args, $(env NAME) only a name the user passed (never the process's
    environment), an undefined $(arg) is a URDFError naming it."""
    body = '<link name="$(arg a)"/><link name="$(env MY_PREFIX)x"/><link name="$(optenv NO q)"/>'
    path = tmp_path / "r.xacro"
    path.write_text(HEAD.format(name="r") + body + "</robot>")
    _, packages = _search_dirs(path, None)
    out = expand_safely(path, {"a": "A", "MY_PREFIX": "p_"}, packages).decode()
    assert 'name="A"' in out and 'name="p_x"' in out and 'name="q"' in out
    os.environ["PINARM_TEST_SECRET"] = "s3cret"
    try:
        path.write_text(HEAD.format(name="r") + '<link name="$(env PINARM_TEST_SECRET)"/></robot>')
        with pytest.raises(XacroUnsafeError, match=r"does not read the environment.*--xacro-arg"):
            expand_safely(path, {}, packages)
    finally:
        del os.environ["PINARM_TEST_SECRET"]
    path.write_text(HEAD.format(name="r") + '<link name="$(arg missing)"/></robot>')
    with pytest.raises(URDFError, match=r"\$\(arg missing\): not given"):
        expand_safely(path, {}, packages)


ESCAPES = {
    # what an attacker writes → the error it must end in
    "class_walk": "${().__class__.__bases__[0].__subclasses__()}",
    "dunder_name": "${__import__('os').system('touch /tmp/pwned')}",
    "lambda": "${(lambda: 1)()}",
    "comprehension": "${[x for x in range(3)]}",
    "method_of_int": "${(1).bit_length()}",
    "format_string": "${'{0.__class__}'.format(1)}",
    "f_string": "${f'{1}'}",
    "type_builtin": "${python.type(1)}",
    "getattr_chain": "${math.sin.__self__}",
}


@pytest.mark.parametrize("name", list(ESCAPES))
def test_python_beyond_arithmetic_is_refused(tmp_path: Path, name: str) -> None:
    """Every way out of arithmetic to Python's objects ends in a URDFError (XacroUnsafeError or
    the expression's own error), and nothing is run."""
    marker = Path("/tmp/pwned")
    marker.unlink(missing_ok=True)
    path = tmp_path / "r.xacro"
    path.write_text(HEAD.format(name="r") + f'<link name="{ESCAPES[name]}"/></robot>')
    _, packages = _search_dirs(path, None)
    with pytest.raises(URDFError, match="xacro"):
        expand_safely(path, {}, packages)
    assert not marker.exists()


def test_files_outside_the_allowed_folders_are_refused(tmp_path: Path) -> None:
    """An include or load_yaml of /etc/passwd, of ../.. or by a symbolic link out of the folder
    is an XacroUnsafeError naming the allowed folders; the file's content never shows."""
    secret = tmp_path / "secret.yaml"
    secret.write_text("token: hunter2\n")
    robot = tmp_path / "robot"
    robot.mkdir()
    (robot / "link.yaml").symlink_to(secret)
    cases = [
        '<xacro:include filename="/etc/passwd"/>',
        '<xacro:include filename="../secret.yaml"/>',
        "<link name=\"${load_yaml('../secret.yaml')['token']}\"/>",
        "<link name=\"${xacro.load_yaml('link.yaml').token}\"/>",
        "<link name=\"${load_yaml('/etc/hostname')}\"/>",
    ]
    for case in cases:
        path = robot / "r.xacro"
        path.write_text(HEAD.format(name="r") + case + "</robot>")
        with pytest.raises(XacroUnsafeError, match="outside") as info:
            pinarm.load_arm(path)
        assert "hunter2" not in str(info.value)


def test_a_fifo_include_is_refused_at_once(tmp_path: Path) -> None:
    """An included FIFO (which blocked xacro for ever) is refused as not a regular file."""
    os.mkfifo(tmp_path / "parts.xacro")
    path = tmp_path / "r.xacro"
    path.write_text(HEAD.format(name="r") + '<xacro:include filename="parts.xacro"/></robot>')
    start = time.perf_counter()
    with pytest.raises(URDFError, match="not a regular file"):
        pinarm.load_arm(path)
    assert time.perf_counter() - start < 5


BOMBS = {
    "power_tower": ("${9**9**9}", "max_int_bits"),
    "big_string": ("${'a' * 10**9}", "max_items"),
    "big_range": ("${len(list(range(10**9)))}", "max_items"),
    "factorial": ("${factorial(10**6)}", "max_int_bits"),
    "format_width": ("${'%999999999d' % 1}", "max_items"),
    "shift": ("${1 &lt;&lt; 10**9}", "max_int_bits"),
}


@pytest.mark.parametrize("name", list(BOMBS))
def test_expressions_that_grow_without_bound_are_named_errors(tmp_path: Path, name: str) -> None:
    """A value that would take gigabytes or hours is refused before it is made, naming the limit."""
    expression, limit = BOMBS[name]
    path = tmp_path / "r.xacro"
    path.write_text(HEAD.format(name="r") + f'<link name="{expression}"/></robot>')
    start = time.perf_counter()
    with pytest.raises(XacroLimitError) as info:
        pinarm.load_arm(path)
    assert info.value.limit == limit
    assert f"xacro_limits.{limit}" in str(info.value)
    assert time.perf_counter() - start < 5


def test_a_macro_that_doubles_per_level_hits_a_limit(tmp_path: Path) -> None:
    """A macro calling itself twice per level (2^depth expansions) ends in a XacroLimitError
    (depth, size or time) within the time limit."""
    body = """<xacro:macro name="b" params="n"><link name="l${n}"/>
      <xacro:b n="${n+1}"/><xacro:b n="${n+1}"/></xacro:macro><xacro:b n="0"/>"""
    path = tmp_path / "r.xacro"
    path.write_text(HEAD.format(name="r") + body + "</robot>")
    start = time.perf_counter()
    with pytest.raises(XacroLimitError):
        pinarm.load_arm(path)
    assert time.perf_counter() - start < pinarm.arm.xacro_limits.max_seconds + 5


def test_circular_properties_and_unbounded_recursion(tmp_path: Path) -> None:
    """a = ${b}, b = ${a} is an error naming the cycle; a macro calling itself for ever ends at
    max_depth."""
    path = tmp_path / "r.xacro"
    path.write_text(
        HEAD.format(name="r")
        + '<xacro:property name="a" value="${b}"/><xacro:property name="b" value="${a}"/>'
        + '<link name="${a}"/></robot>'
    )
    with pytest.raises(URDFError, match="circular property definition: a -> b -> a"):
        pinarm.load_arm(path)
    path.write_text(
        HEAD.format(name="r") + '<xacro:macro name="m"><xacro:m/></xacro:macro><xacro:m/></robot>'
    )
    with pytest.raises(XacroLimitError) as info:
        pinarm.load_arm(path)
    assert info.value.limit == "max_depth"


def test_trust_xacro_runs_the_xacro_package(tmp_path: Path) -> None:
    """trust_xacro=True expands with xacro (here: the real environment is read), the default
    refuses the same file."""
    path = tmp_path / "r.xacro"
    os.environ["PINARM_TEST_NAME"] = "from_env"
    try:
        path.write_text(
            HEAD.format(name="r")
            + '<link name="base"/><link name="$(env PINARM_TEST_NAME)"><inertial><mass value="1"/>'
            '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>'
            '<joint name="j" type="continuous"><parent link="base"/>'
            '<child link="$(env PINARM_TEST_NAME)"/><axis xyz="0 0 1"/></joint></robot>'
        )
        with pytest.raises(XacroUnsafeError):
            pinarm.load_arm(path)
        arm = pinarm.load_arm(path, trust_xacro=True)
        assert "from_env" in arm.link_masses
    finally:
        del os.environ["PINARM_TEST_NAME"]


# -- differential fuzzing: random xacro programs, the safe expansion against xacro's ----------

NUMBER = st.one_of(
    st.integers(-50, 50), st.floats(-10, 10, allow_nan=False).map(lambda x: round(x, 3))
)
OPS = st.sampled_from(["+", "-", "*", "/", "**", "%", "//"])


@st.composite
def expression(draw: st.DrawFn, depth: int = 0) -> str:
    if depth > 2 or draw(st.booleans()):
        return draw(st.one_of(NUMBER.map(str), st.sampled_from(["p0", "p1", "pi", "sin(p0)"])))
    kind = draw(st.sampled_from(["bin", "if", "cmp", "call"]))
    a, b = draw(expression(depth + 1)), draw(expression(depth + 1))
    if kind == "bin":
        return f"({a} {draw(OPS)} {b})"
    if kind == "if":
        return f"({a} if {b} &gt; 0 else {draw(expression(depth + 1))})"
    if kind == "cmp":
        return f"({a} == {b})"
    return f"{draw(st.sampled_from(['max', 'min', 'round', 'float']))}({a})"


@st.composite
def program(draw: st.DrawFn) -> str:
    props = [f'<xacro:property name="p{i}" value="{draw(NUMBER)}"/>' for i in range(2)]
    lazy = f'<xacro:property name="q" value="${{{draw(expression())}}}"/>'
    macro = (
        '<xacro:macro name="m" params="x y:=2 *b"><link name="m_${x}">'
        '<xacro:insert_block name="b"/></link></xacro:macro>'
    )
    calls = [
        f'<xacro:m x="{i}"><inertial><mass value="${{{draw(expression())}}}"/></inertial></xacro:m>'
        for i in range(draw(st.integers(0, 2)))
    ]
    cond = f'<xacro:if value="${{{draw(expression())} &gt; 0}}"><link name="c"/></xacro:if>'
    return "".join([*props, lazy, macro, *calls, cond, '<link name="q_${q}"/>'])


def _differential(tmp_path: Path, body: str) -> None:
    path = tmp_path / "f.xacro"
    path.write_text(HEAD.format(name="f") + body + "</robot>")
    _, packages = _search_dirs(path, None)
    try:
        truth: str | None = canonical(expand_xacro(path, {}, packages))
    except URDFError:
        truth = None  # xacro refuses it (a ZeroDivisionError, an overflow …)
    try:
        safe: str | None = canonical(expand_safely(path, {}, packages))
    except URDFError:
        safe = None
    assert safe == truth or safe is None, body  # the safe expansion never differs silently
    if truth is None:
        assert safe is None, body


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(body=program())
def test_random_programs_expand_as_xacro_expands_them(tmp_path: Path, body: str) -> None:
    """Random programs of properties, lazy expressions, macros with blocks and conditionals: the
    safe expansion equals xacro's, or both refuse the program (a division by zero …)."""
    _differential(tmp_path, body)


@pytest.mark.fuzz
@settings(
    max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(body=program())
def test_random_programs_many(tmp_path: Path, body: str) -> None:
    """The same at a large size (pytest -m fuzz)."""
    _differential(tmp_path, body)
