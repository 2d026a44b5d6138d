"""Mutation testing of the stage modules with mutmut 3.8.1 (issue 15).

Run ``python benchmarks/mutation.py [MODULE ...] [--max-children 2]`` from
the repository (default: every module in ``SELECTIONS``).  For each module
the working tree (tracked and untracked, not ignored, files as they are now)
is copied into a scratch directory, a ``[mutmut]`` section is written into
its ``setup.cfg`` that mutates ``synthesis/<module>.py`` alone (or every file of the
package ``synthesis/<module>/``, e.g. ``gears``) and runs the
module's own test selection, and ``mutmut run`` is started there, so the
repository never gets a ``mutants/`` folder.

Per module it prints the mutants, killed, survived (by name), "no tests",
timeouts and the kill rate

    killed / (total − equivalent),

where a "no tests" mutant counts as a survivor (no test reaches it) and an
equivalent mutant — listed with its reason in
``benchmarks/mutation_equivalent.txt`` (``name  reason`` a line, ``#``
comments) — is left out of both counts.  Each module's raw verdicts are
merged into ``benchmarks/mutation_results.json`` (``--store``), and the
report ``benchmarks/MUTATION.md`` (``--results``) is written from all the
modules stored there, with the diff of every surviving mutant (what
``mutmut show NAME`` prints), so a reader sees what no test noticed.
``--report-only`` rewrites the report (after editing the equivalent list)
without running mutmut.  ``--survivors`` reruns only a module's stored
survivors, and every mutant of a mutated file changed since the stored run
(its mutants are renumbered); the others keep their stored verdicts, since
adding tests cannot revive a killed mutant.  The ``tree`` column then shows
both commits.

The runs take minutes a module on two cores: every surviving mutant runs
every test that reaches its function.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EQUIVALENT = ROOT / "benchmarks" / "mutation_equivalent.txt"

# The tests that exercise each module: its own file first, then the files of
# the stages that call it with the paper's values.
# The 3-DOF k > n+1 hyperplanes (15 s of CPU) and the 4-DOF substitution (6 s) run for every
# surviving mutant; the smaller cases of the same tests cover the same code.
SLOW_MINORS = [
    "--deselect", "tests/test_minors.py::test_k_above_n_plus_1_gives_the_hyperplanes_of_the_full_domain[3]",
    "--deselect", "tests/test_minors.py::test_named_minors_substitute_back_to_the_determinants_in_tooth_numbers[4]",
]
SELECTIONS: dict[str, list[str]] = {
    "kinematics": ["tests/test_mechanism.py", "tests/test_minors.py", *SLOW_MINORS],
    "statics": ["tests/test_statics.py", "tests/test_analysis.py"],
    "domain": ["tests/test_domain.py"],
    "sizing": ["tests/test_sizing.py"],
    "exact": ["tests/test_exact.py", "tests/test_statics.py", "tests/test_sizing.py", "tests/test_analysis.py"],
    "analysis": ["tests/test_analysis.py", "tests/test_statics.py"],
    "minors": ["tests/test_minors.py", "tests/test_mutants_minors.py", *SLOW_MINORS[:2]],
    "failsafe": ["tests/test_statics_failsafe.py"],
    "patterns": ["tests/test_patterns.py", "tests/test_patterns_contract.py"],
    "effector": ["tests/test_effector.py", "tests/test_effector_by_hand.py", "tests/test_cli_dynamics.py"],
    "gears": ["tests/test_gears.py", "tests/test_gears_contract.py"],
    "ellipsoid": ["tests/test_properties_ellipsoid.py", "tests/test_effector.py", "tests/test_effector_by_hand.py",
                  "tests/test_cli_dynamics.py"],
    # workspace and dynamics: fast hand-checked tests on small arms (the sweeps of test_effector.py are slow)
    "workspace": ["tests/test_mutants_workspace.py"],
    "dynamics": ["tests/test_mutants_dynamics.py", "tests/test_dynamics.py", "tests/test_chain.py"],
    "construction": ["tests/test_mutants_construction.py", "tests/test_mechanism.py", "tests/test_mechanism_views.py", "tests/test_mutants_spec.py",
                     "tests/test_spec.py"],
    "spec": ["tests/test_mutants_spec.py", "tests/test_spec.py", "tests/test_mechanism.py"],
    # io: its own readers and printers; test_io.py's other tests (atomic files, CLI folders) reach
    # synthesis.files, not io, and would run a catalog build for every mutant of parse_number.
    "io": ["tests/test_mutants_io.py", *[f"tests/test_io.py::{t}" for t in (
        "test_json_non_finite_constants_are_input_errors", "test_non_finite_numbers_are_input_errors",
        "test_huge_and_tiny_numbers_stay_exact", "test_products_print_in_natural_order",
        "test_natural_order_reads_back_and_each_product_is_sorted", "test_sums_of_monomials_keep_sympys_term_order",
        "test_products_of_symbols_print_as_sympys_unevaluated_products")]],
    "enumeration": ["tests/test_enumeration.py", "tests/test_patterns.py", "tests/test_properties_counting.py"],
    # simulate/*: one file at a time, the non-slow tests (short horizons, one-DOF trains)
    "simulate/plant": ["tests/test_mutants_simulate.py", "tests/test_simulate.py", *[f"tests/test_audit_survivors.py::{t}" for t in (
        "test_line_model_reflects_damping_by_ratio_squared", "test_line_model_equals_mesh_model_on_one_mesh_lines")]],
    "simulate/control": ["tests/test_mutants_simulate.py", "tests/test_simulate.py", "tests/test_properties_allocation.py"],
    "simulate/meshes": ["tests/test_mutants_simulate.py", "tests/test_simulate.py",
                        "tests/test_audit_survivors.py::test_line_model_equals_mesh_model_on_one_mesh_lines"],
    "simulate/trajectory": ["tests/test_mutants_simulate.py", "tests/test_simulate.py"],
    "simulate/integrate": ["tests/test_mutants_simulate.py", "tests/test_simulate.py"],
    "simulate/simulation": ["tests/test_mutants_simulate.py", "tests/test_simulate.py"],
    "simulate/plot": ["tests/test_mutants_simulate.py", "tests/test_simulate.py"],
    # design/*: the fast tests only; test_design.py's module fixtures run the whole design search (4 s a mutant),
    # and rank's searches (test_mutants_design_rank.py) reach optimum through the same functions the others test.
    "design/optimum": ["tests/test_mutants_design.py", "tests/test_audit_survivors.py::test_float_ratings_k_n_plus_2_issue_case",
                       "tests/test_audit_survivors.py::test_float_ratings_k_n_plus_2_random",
                       "tests/test_design.py::test_the_end_effector_optimum_matches_a_brute_force_grid"],
    "design/rank": ["tests/test_mutants_design_rank.py",
                    "tests/test_design.py::test_the_exact_senses_confirmed_are_the_least_of_every_choice"],
    "design/requirement": ["tests/test_mutants_design_requirement.py", "tests/test_design_gears.py::test_bad_gear_keys_are_one_line"],
    "design/output": ["tests/test_mutants_design_output.py"],
    "design/performance": ["tests/test_mutants_design_performance.py",
                           "tests/test_design.py::test_the_float_end_effector_ratings_agree_with_sampling_the_ellipsoids"],
    "counting": ["tests/test_mutants_counting.py", "tests/test_properties_counting.py", "tests/test_patterns.py", "tests/test_enumeration.py"],
    # catalog: entries of 1- and 2-DOF patterns (and eight 3-DOF ones), no catalog build; test_catalog.py's
    # fast tests build the 2-DOF catalog with its PDF for every mutant, its 3- and 4-DOF checks are slow.
    "catalog": ["tests/test_mutants_catalog.py", "tests/test_audit_survivors.py::test_catalog_null_vector_first_sign[2]"],
    # report: the 1-DOF folder without its PDF and plots (recorders stand in for them); the PDF and the
    # plots themselves are test_report.py's slow tests.
    "report": ["tests/test_mutants_report.py", *[f"tests/test_report.py::{t}" for t in (
        "test_legend_of_the_experimental_arm_by_hand", "test_report_data_reproduces_eq_15_to_19_and_25",
        "test_report_bad_input")]],
}
DEFAULT = ["kinematics", "statics", "domain", "sizing", "exact", "analysis", "minors"]

KILLED = {"killed"}
TIMEOUT = {"timeout"}
NO_TESTS = {"no tests"}
SURVIVED = {"survived", "suspicious", "skipped", "not checked"}


@dataclass(frozen=True)
class ModuleResult:
    """The mutmut verdicts for one module, with the equivalent mutants left out."""

    module: str
    status: dict[str, str]
    equivalent: dict[str, str]
    seconds: float
    diffs: dict[str, str]
    commit: str = ""

    def to_json(self) -> dict:
        return {"status": self.status, "seconds": round(self.seconds, 1), "diffs": self.diffs,
                "tests": SELECTIONS.get(self.module, []), "commit": self.commit}

    @classmethod
    def from_json(cls, module: str, data: dict, equivalent: dict[str, str]) -> ModuleResult:
        eq = {n: r for n, r in equivalent.items() if n in data["status"]}
        return cls(module, data["status"], eq, data["seconds"], data["diffs"], data.get("commit", ""))

    def names(self, kinds: set[str]) -> list[str]:
        return sorted(n for n, s in self.status.items() if s in kinds and n not in self.equivalent)

    @property
    def counted(self) -> int:
        return len([n for n in self.status if n not in self.equivalent])

    @property
    def kill_rate(self) -> float:
        killed = len(self.names(KILLED | TIMEOUT))
        return killed / self.counted if self.counted else 1.0

    def to_text(self) -> str:
        lines = [
            f"{self.module}: {len(self.status)} mutants, {len(self.names(KILLED))} killed, "
            f"{len(self.names(TIMEOUT))} timeouts, {len(self.names(SURVIVED))} survived, "
            f"{len(self.names(NO_TESTS))} no tests, {len(self.equivalent)} equivalent; "
            f"kill rate {self.kill_rate:.1%} ({self.seconds:.0f} s)"
        ]
        for name in self.names(SURVIVED):
            lines.append(f"    survived: {name}")
        untested: dict[str, int] = {}
        for name in self.names(NO_TESTS):
            untested[function_of(name)] = untested.get(function_of(name), 0) + 1
        lines += [f"    no tests: {f} ({c} mutants)" for f, c in sorted(untested.items())]
        return "\n".join(lines)


def load_equivalent(path: Path = EQUIVALENT) -> dict[str, str]:
    """The equivalent mutants, ``{name: reason}``, from ``name  reason`` lines."""
    if not path.exists():
        return {}
    out = {}
    for line in path.read_text().splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            name, _, reason = line.partition(" ")
            out[name] = reason.strip()
    return out


def scratch_copy(dest: Path) -> None:
    """Copy the working tree's files (tracked and untracked, not ignored) to ``dest``."""
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT, check=True, capture_output=True,
    ).stdout.decode().split("\0")
    for name in filter(None, files):
        src = ROOT / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)


# Appended to the scratch copy's tests/conftest.py.  mutmut forks every mutant's
# run from the process that ran the clean suite, so a memoised function
# (functools.lru_cache) would hand a mutant the values the unmutated code
# cached, and a mutant of a function called only under a cache (counting's
# _place under _children) would never run.  Emptying every cache of the
# package before each test makes each test compute what it reads, in the
# stats run (which tests reach a function) and in every mutant's run.
FRESH_CACHES = """

def pytest_runtest_setup(item):
    \"\"\"Empty the package's memoised functions before each test (benchmarks/mutation.py).\"\"\"
    for name, module in list(sys.modules.items()):
        if name == "synthesis" or name.startswith("synthesis."):
            for value in list(vars(module).values()):
                if callable(getattr(value, "cache_clear", None)):
                    value.cache_clear()
"""


def mutated_files(module: str) -> list[str]:
    """The files mutated for ``module``: ``synthesis/<module>.py``, or every file of the package."""
    package = ROOT / "synthesis" / module
    if package.is_dir():
        return [f"synthesis/{module}/{f.name}" for f in sorted(package.glob("*.py")) if f.name != "__init__.py"]
    return [f"synthesis/{module}.py"]


def mutmut_config(module: str, tests: list[str]) -> str:
    """The ``[mutmut]`` section of ``setup.cfg`` for one module and its tests."""
    def block(items: list[str]) -> str:
        return "".join(f"\n    {item}" for item in items)
    return (
        "[mutmut]\n"
        "source_paths = synthesis/\n"
        "only_mutate =" + block(mutated_files(module)) + "\n"
        "pytest_add_cli_args =" + block(["-p", "no:cacheprovider", "-o", "addopts=", "-q", "-m", "not slow"]) + "\n"
        "pytest_add_cli_args_test_selection =" + block(tests) + "\n"
        "also_copy =" + block(["templates/", "examples/", "README.md", "catalogs/"]) + "\n"
    )


# What ``mutmut show NAME`` prints, for many names in one process (mutmut
# reads its configuration from the working directory when it is imported).
DIFFS = """
import json, sys
from mutmut.mutation.diff_apply import get_diff_for_mutant
def path(name):
    return name.rsplit(".", 1)[0].replace(".", "/") + ".py"
json.dump({name: get_diff_for_mutant(name, path=path(name)) for name in sys.argv[1:]}, sys.stdout)
"""


def mutant_diffs(work: Path, names: list[str]) -> dict[str, str]:
    """The diff of each named mutant, ``{name: unified diff}``."""
    if not names:
        return {}
    out = subprocess.run([sys.executable, "-c", DIFFS, *names], cwd=work,
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def function_of(name: str) -> str:
    """The mutated function of a mutant name, ``synthesis.m.x_f__mutmut_3`` → ``f``."""
    return name.rsplit(".", 1)[1].removeprefix("x").removeprefix("_").rsplit("__mutmut_", 1)[0]


def rerun_names(module: str, previous: dict) -> list[str]:
    """For ``--survivors``: the stored survivors, and every mutant of a file changed since the stored run."""
    names = [n for n, s in previous["status"].items() if s not in KILLED | TIMEOUT]
    since = previous["commit"].split("+")[-1]
    changed = subprocess.run(["git", "diff", "--name-only", since, "--", *mutated_files(module)],
                             cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    return names + [f.removesuffix(".py").replace("/", ".") + ".*" for f in changed]


def run_module(module: str, *, max_children: int, equivalent: dict[str, str], previous: dict | None = None) -> ModuleResult:
    """Mutate ``synthesis/<module>.py`` in a scratch copy and collect mutmut's verdicts.

    With ``previous`` (a stored run) only :func:`rerun_names` run; the other
    mutants keep their stored verdict (killed stays killed when tests are only added).
    """
    mutmut = [sys.executable, "-m", "mutmut"]
    # the commit the scratch copy starts from (plus any uncommitted edits)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    names = [] if previous is None else rerun_names(module, previous)
    with tempfile.TemporaryDirectory(prefix=f"mutation-{module.replace('/', '-')}-") as tmp:
        work = Path(tmp)
        scratch_copy(work)
        with open(work / "tests" / "conftest.py", "a") as conftest:
            conftest.write(FRESH_CACHES)
        with open(work / "setup.cfg", "a") as cfg:
            cfg.write("\n" + mutmut_config(module, SELECTIONS[module]))
        start = time.monotonic()
        proc = subprocess.run(mutmut + ["run", "--max-children", str(max_children), *names],
                              cwd=work, capture_output=True, text=True)
        seconds = time.monotonic() - start
        if not all((work / "mutants" / f"{f}.meta").exists() for f in mutated_files(module)):
            sys.exit(f"mutation: mutmut failed on {module}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
        listed = subprocess.run(mutmut + ["results", "--all", "true"], cwd=work,
                                capture_output=True, text=True, check=True).stdout
        status = dict(line.strip().split(": ", 1) for line in listed.splitlines() if ": " in line)
        if previous is not None:
            rerun = [n for n in status if any(fnmatch.fnmatch(n, g) for g in names)]
            status = {n: s if n in rerun else previous["status"].get(n, s) for n, s in status.items()}
            seconds += previous["seconds"]
            commit = f"{previous['commit']}+{commit}"
        diffs = mutant_diffs(work, [n for n, s in status.items() if s not in KILLED | TIMEOUT])
    eq = {n: r for n, r in equivalent.items() if n in status}
    return ModuleResult(module, status, eq, seconds, diffs, commit)


def to_markdown(results: list[ModuleResult]) -> str:
    """The results file: a table per module, the survivors' diffs, the equivalent mutants."""
    counted = sum(r.counted for r in results)
    killed = sum(len(r.names(KILLED | TIMEOUT)) for r in results)
    lines = [
        "# Mutation testing (mutmut 3.8.1)",
        "",
        "Written by `python benchmarks/mutation.py`. Kill rate = killed (timeouts included) / "
        "(mutants − equivalent); \"no tests\" mutants count as survivors.",
        "",
        "| module | tests | mutants | killed | timeouts | survived | no tests | equivalent | kill rate | time | tree |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r.module} | {' '.join(dict.fromkeys(t.split('::')[0] for t in SELECTIONS[r.module] if t.startswith('tests/')))} | {len(r.status)} | {len(r.names(KILLED))} | "
            f"{len(r.names(TIMEOUT))} | {len(r.names(SURVIVED))} | {len(r.names(NO_TESTS))} | "
            f"{len(r.equivalent)} | {r.kill_rate:.1%} | {r.seconds:.0f} s | {r.commit or 'n/a'} |"
        )
    rate = killed / counted if counted else 1.0
    lines += ["", f"Overall: {killed} of {counted} counted mutants killed, {rate:.1%}.", ""]
    for r in results:
        survivors = r.names(SURVIVED | NO_TESTS)
        if survivors:
            lines += [f"## Survivors in {r.module}", ""]
            for name in survivors:
                lines += [f"### {name} ({r.status[name]})", "", "```diff", r.diffs.get(name, ""), "```", ""]
    eq = [(r.module, n, why) for r in results for n, why in sorted(r.equivalent.items())]
    if eq:
        lines += ["## Equivalent mutants (not counted)", ""]
        lines += [f"- `{n}`: {why}" for _, n, why in eq]
        lines.append("")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("modules", nargs="*", metavar="MODULE",
                        help=f"modules of synthesis/ to mutate (default: {' '.join(DEFAULT)})")
    parser.add_argument("--max-children", type=int, default=2)
    parser.add_argument("--results", type=Path, default=ROOT / "benchmarks" / "MUTATION.md")
    parser.add_argument("--store", type=Path, default=ROOT / "benchmarks" / "mutation_results.json",
                        help="the raw verdicts of every module run so far (merged; the report covers them all)")
    parser.add_argument("--survivors", action="store_true",
                        help="rerun only the stored survivors (and every mutant of a file changed since); "
                             "the others keep their stored verdicts")
    parser.add_argument("--report-only", action="store_true",
                        help="run nothing: rewrite the report from the stored verdicts and the equivalent list")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.modules) - set(SELECTIONS))
    if unknown:
        parser.error(f"no test selection for {', '.join(unknown)}; choose from {', '.join(SELECTIONS)}")
    equivalent = load_equivalent()
    store = json.loads(args.store.read_text()) if args.store.exists() else {}
    for module in [] if args.report_only else args.modules or DEFAULT:
        previous = store.get(module) if args.survivors else None
        result = run_module(module, max_children=args.max_children, equivalent=equivalent, previous=previous)
        print(result.to_text(), flush=True)
        store[module] = result.to_json()
        args.store.write_text(json.dumps(store, indent=1, sort_keys=True, ensure_ascii=False) + "\n")
    results = [ModuleResult.from_json(m, store[m], equivalent) for m in SELECTIONS if m in store]
    if args.report_only:
        print("\n".join(r.to_text() for r in results))
    counted = sum(r.counted for r in results)
    killed = sum(len(r.names(KILLED | TIMEOUT)) for r in results)
    print(f"overall: {killed}/{counted} = {killed / max(counted, 1):.1%}")
    args.results.write_text(to_markdown(results) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
