"""Issue 22: catalog builds as shard tasks (local pool, real Dask), resumable, and the Parquet/DuckDB store."""

import hashlib
import json
import multiprocessing
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from synthesis.catalog import build_catalog
from synthesis.shards import run_tasks, shard_folder
from synthesis.cli import main
from synthesis.store import DATABASE, STORE, parse_where, query, read_entries

ROOT = Path(__file__).resolve().parents[1]


def digest(folder: Path, *, database: bool = False) -> dict[str, str]:
    """Every file's sha256; the DuckDB index is left out unless ``database`` (it is not byte-deterministic)."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file() and (database or p.name != DATABASE)}


@pytest.fixture(scope="module")
def three(tmp_path_factory):
    """The 3-DOF catalog, built in this process (jobs=1), no PDF."""
    return build_catalog(3, tmp_path_factory.mktemp("s") / "c3", pdf=False)


def _entries(folder: Path) -> list[dict]:
    return json.loads((folder / "catalog.json").read_text())["entries"]


@pytest.mark.slow
def test_the_store_holds_every_entry_of_catalog_json(three):
    entries = _entries(three)
    assert read_entries(three) == entries  # the entry column is catalog.json's entry, byte for byte after parsing
    assert [e["name"] for e in read_entries(three, family="g3e")] == [f"g3e-{i}" for i in range(1, 6)]
    shards = sorted((three / STORE).iterdir())
    assert [p.name for p in shards] == ["00001-g4-1.parquet", "00002-g3s-1.parquet", "00003-g3e-1.parquet",
                                        "00004-g2s2-1.parquet", "00005-g2se-1.parquet"]
    table = pq.read_table(shards[3])
    assert str(table.schema.field("nonzeros").type) == "int32" and str(table.schema.field("least_coupled").type) == "bool"
    rows = query(three, columns=["name", "nonzeros", "gear_wheels", "least_coupled", "columns", "graph_svg", "pattern"])
    assert [(r["name"], r["nonzeros"], r["gear_wheels"], r["least_coupled"]) for r in rows] == [
        (e["name"], e["nonzeros"], e["gear_wheels"], e["least_coupled"]) for e in entries]
    assert rows[0]["columns"] == "[1,3] [1,3] [1,3] [1,3]" and rows[0]["pattern"] == "# # # #\n# # # #\n# # # #"
    assert rows[0]["graph_svg"] == (three / "graphs" / "g4-1.svg").read_text()


#: (--where, the same filter written over a catalog.json entry)
WHERES = [
    ("nonzeros <= 7 AND motors_on_moving_links = 0", lambda e: e["nonzeros"] <= 7 and e["motors_on_moving_links"] == 0),
    ("nonzeros <= 8 AND motors_on_moving_links <= 1", lambda e: e["nonzeros"] <= 8 and e["motors_on_moving_links"] <= 1),
    ("least_coupled = true OR gear_wheels < 8", lambda e: e["least_coupled"] or e["gear_wheels"] < 8),
    ("NOT (family = 'g4' OR family = 'g2se') AND nonzeros > 8",
     lambda e: not (e["family"] in ("g4", "g2se")) and e["nonzeros"] > 8),
    ("(nonzeros = 9 OR nonzeros = 11) AND NOT least_coupled = true",
     lambda e: e["nonzeros"] in (9, 11) and not e["least_coupled"]),
    ("sign_class = 'fixed' OR null_vector_signs LIKE '+-+%'",
     lambda e: "?" not in e["null_vector_signs"] or "".join(e["null_vector_signs"]).startswith("+-+")),
    ("failsafe != 'none' OR every_torque_reachable = false",
     lambda e: any(e["failsafe"]["backlash_control_survives"]) or not e["failsafe"]["every_torque_reachable"]),
    ("name = 'g2s-2' or (dof = 4 and index >= 20 and not gear_wheels >= 14)",
     lambda e: e["name"] == "g2s-2" or (len(e["pattern"]) == 4 and e["index"] >= 20 and not e["gear_wheels"] >= 14)),
]


def _check_wheres(folder: Path, entries: list[dict]) -> None:
    hits = 0
    for where, keep in WHERES:
        expected = [e["name"] for e in entries if keep(e)]
        assert [r["name"] for r in query(folder, where, columns=["name"])] == expected, where
        hits += bool(expected) and len(expected) < len(entries)
    assert hits >= 5  # most conditions cut the catalog, neither empty nor whole


def test_query_of_the_3dof_store_equals_a_filter_over_catalog_json(three, tmp_path):
    entries = _entries(three)
    _check_wheres(three, entries)
    # an older folder with catalog.json alone is queried the same way (rows built from it, nothing written)
    old = tmp_path / "old"
    old.mkdir()
    shutil.copy(three / "catalog.json", old)
    _check_wheres(old, entries)
    assert sorted(p.name for p in old.iterdir()) == ["catalog.json"]


@pytest.mark.slow
def test_query_of_the_4dof_store_equals_a_filter_over_catalog_json(tmp_path):
    four = build_catalog(4, tmp_path / "c4", jobs=2, pdf=False, sketches=False)
    _check_wheres(four, _entries(four))
    committed = json.loads((ROOT / "catalogs" / "4dof" / "catalog.json").read_text())["entries"]
    _check_wheres(ROOT / "catalogs" / "4dof", committed)


def test_query_command_formats(three, capsys):
    where = "nonzeros <= 6"
    assert main(["catalog", "query", str(three), "--where", where, "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == ["g2se-6", "g2se-8"] and rows[0]["motors_on_moving_links"] == 2
    assert main(["catalog", "query", str(three), "--where", where, "--format", "csv", "--columns", "name,columns"]) == 0
    assert capsys.readouterr().out == 'name,columns\ng2se-6,"[1,3] [1,1] [2,2] [3,3]"\ng2se-8,"[1,2] [1,1] [2,3] [3,3]"\n'
    assert main(["catalog", "query", str(three), "--where", where]) == 0
    text = capsys.readouterr().out.splitlines()
    assert text[0].split()[:3] == ["position", "name", "family"] and text[-1] == "(2 rows)" and len(text) == 4


HOSTILE = [
    "1=1; DROP TABLE x",
    "name = 'a' OR 1=1 --",
    "name = 'a'; DELETE FROM entries",
    "nonzeros <= 14) OR (1 = 1",
    "(nonzeros <= 14",
    "secret = 1",
    "nonzeros <= '14'",
    "name = 'unterminated",
    "nonzeros <= 14 AND",
    "",
    "name = 'x' UNION SELECT * FROM duckdb_tables()",
    "least_coupled = 1",
    "name = \"g4-1\"",
]


@pytest.mark.parametrize("where", HOSTILE)
def test_a_malformed_or_hostile_where_is_one_line_and_changes_nothing(three, capsys, where):
    before = digest(three, database=True)
    assert main(["catalog", "query", str(three), "--where", where]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1 and "--where" in captured.err, captured.err
    assert digest(three, database=True) == before


def test_where_values_are_bound_not_pasted():
    sql, params = parse_where("name = 'x'' OR ''1''=''1' AND family LIKE '%'")
    assert sql == '("name" = ? AND "family" LIKE ?)' and params == ["x' OR '1'='1", "%"]
    assert parse_where("NOT NOT nonzeros IS NOT NULL") == ('NOT NOT "nonzeros" IS NOT NULL', [])


# --- builds through Dask ------------------------------------------------------------------


@pytest.mark.slow
def test_a_dask_local_cluster_build_equals_the_local_build(three, tmp_path):
    dask = build_catalog(3, tmp_path / "c3", pdf=False, scheduler="local:2")
    assert digest(dask) == digest(three)
    assert query(dask, "nonzeros <= 8") == query(three, "nonzeros <= 8")


@pytest.mark.slow
def test_a_5dof_sample_through_dask_equals_the_local_build(tmp_path):
    # two small 5-DOF families, cut into shards of 16: the store is the output, documents for one family
    sample = dict(only=["6.0.0.0.0", "5.0.0.0.1"], families=["5.0.0.0.1"], pdf=False, shard_size=16)
    local = build_catalog(5, tmp_path / "local", jobs=2, **sample)
    dask = build_catalog(5, tmp_path / "dask", scheduler="local:2", **sample)
    assert digest(dask) == digest(local)
    assert len(list((local / STORE).iterdir())) == 6 and not (local / "catalog.json").exists()
    assert (local / "families" / "5.0.0.0.1" / "index.md").read_text().count("\n## 5.0.0.0.1-") == 42
    entries = read_entries(local)
    assert [e["family"] for e in entries] == ["6.0.0.0.0"] * 42 + ["5.0.0.0.1"] * 42
    rows = query(local, "motors_on_moving_links <= 1 AND least_coupled = true", columns=["name"])
    expected = [e["name"] for e in entries if e["motors_on_moving_links"] <= 1 and e["least_coupled"]]
    assert [r["name"] for r in rows] == expected and {e.split("-")[0] for e in expected} == {"6.0.0.0.0", "5.0.0.0.1"}


@pytest.mark.slow
def test_a_killed_dask_worker_loses_nothing(three, tmp_path):
    # shards of 2 entries: one worker is killed (SIGKILL) when the first shard is in; its task runs again elsewhere
    from dask.distributed import Client

    from synthesis.shards import _local_cluster

    # the cluster of --scheduler local:2, its own here (one of its workers is killed)
    with _local_cluster(2, "synthesis.catalog_build") as cluster, Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
        killed = []

        def kill_one(_data):
            if not killed:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])

        out = build_catalog(3, tmp_path / "c3", pdf=False, scheduler=cluster.scheduler_address, shard_size=2,
                            on_entry=kill_one)
        assert killed and pids[0] not in client.run(os.getpid).values()
    assert [e["name"] for e in read_entries(out)] == [e["name"] for e in _entries(three)]
    assert _entries(out) == _entries(three)
    assert not shard_folder(out).exists()


# --- interrupted builds resume ------------------------------------------------------------


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


def _sleep(seconds: float) -> bytes:
    time.sleep(seconds)
    return b"slept"


def test_an_abandoned_pool_leaves_no_worker_or_thread_behind():
    """A pool of run_tasks abandoned midway (as a signal's Terminated in the consumer does) ends at once.

    Its workers are ended and its manager thread joined without waiting for the running task.
    Would catch: the manager thread left running until the interpreter's exit, where it can close
    its wake-up pipe while concurrent.futures' _python_exit writes to it, so that a traceback
    (OSError: Bad file descriptor) follows a signalled catalog build's one line, as it did once
    in a CI run of tests/test_cli_signals.py.
    """
    start = time.monotonic()
    results = run_tasks(_sleep, {"quick": (0.0,), "slow": (60.0,), "queued": (60.0,)}, jobs=2)
    assert next(results) == ("quick", b"slept")
    results.close()
    assert time.monotonic() - start < 30  # the running 60-s task was not waited for
    assert multiprocessing.active_children() == []
    assert not [t for t in threading.enumerate() if type(t).__name__ == "_ExecutorManagerThread"]


@pytest.mark.parametrize("stop, jobs", [(signal.SIGKILL, 1), (signal.SIGINT, 1), (signal.SIGTERM, 1), (signal.SIGKILL, 2)],
                         ids=["killed", "interrupted", "terminated", "pool-killed"])
@pytest.mark.slow
def test_an_interrupted_build_resumes_to_the_same_bytes(three, tmp_path, stop, jobs):
    out = tmp_path / "c3"
    shards = shard_folder(out)
    # the build pauses at its first finished entry (SYNTHESIS_PAUSE_AT, synthesis.files.checkpoint),
    # after the first shard is written: the signal arrives then, not after a race with the build
    build = subprocess.Popen([sys.executable, "-m", "synthesis", "catalog", "--dof", "3", "--out", str(out),
                              "--jobs", str(jobs), "--no-pdf"], stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True, env=dict(os.environ, SYNTHESIS_PAUSE_AT="catalog-entry"),
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        said = []
        while (line := build.stderr.readline()) != "synthesis-pause: catalog-entry\n":
            assert line, f"the build ended before its first entry: {''.join(said)}"
            said.append(line)
        assert list(shards.glob("*.parquet"))
        workers = [int(p) for p in Path(f"/proc/{build.pid}/task/{build.pid}/children").read_text().split()]
        assert len(workers) == (jobs if jobs > 1 else 0)
        build.send_signal(stop)
        assert build.wait(timeout=120) != 0
        # the pool's workers end with the build, even one killed outright (none left computing)
        deadline = time.monotonic() + 30
        while any(map(_alive, workers)) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(map(_alive, workers))
    finally:
        build.kill()
        build.wait()
    kept = sorted(p.name for p in shards.glob("*.parquet"))
    assert 1 <= len(kept) < 5 and not out.exists()
    for p in shards.glob("*.parquet"):
        assert pq.read_table(p).num_rows > 0  # every kept shard is whole (written under a temporary name)
    # without --resume the shards are not thrown away: one line, exit 2
    assert main(["catalog", "--dof", "3", "--out", str(out), "--no-pdf"]) == 2
    assert sorted(p.name for p in shards.glob("*.parquet")) == kept
    computed = []
    build_catalog(3, out, pdf=False, resume=True, on_entry=lambda e: computed.append(e["name"]))
    assert digest(out) == digest(three)
    assert len(computed) == 34 and not shards.exists()


def test_resume_refuses_the_shards_of_another_build(tmp_path, capsys):
    out = tmp_path / "c"
    home = shard_folder(out)
    home.mkdir()
    (home / "plan.json").write_text(json.dumps({"tool": "synthesis catalog", "dof": 3}))
    (home / "00001-g4-1.parquet").write_bytes(b"a shard of that build")
    assert main(["catalog", "--dof", "2", "--out", str(out), "--resume", "--no-pdf"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "another build" in err and "dof" in err
    assert not out.exists() and home.exists()


@pytest.mark.slow
def test_bad_scheduler_and_build_options_are_one_line(tmp_path, capsys):
    assert main(["catalog", "--dof", "2", "--out", str(tmp_path / "c"), "--scheduler", "local:zero"]) == 2
    assert "local:N" in capsys.readouterr().err
    # no scheduler listens on port 1: one line after the client's time-out (1 s here, 10 s by default),
    # and no shard folder left
    import dask

    with dask.config.set({"synthesis.scheduler-timeout": "1s"}):
        assert main(["catalog", "--dof", "2", "--out", str(tmp_path / "c"), "--scheduler", "tcp://127.0.0.1:1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot reach 'tcp://127.0.0.1:1'" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == []
    assert main(["catalog", "--dof", "5", "--out", str(tmp_path / "d"), "--family", "g9"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    with pytest.raises(SystemExit) as stop:
        main(["catalog", "--out", str(tmp_path / "e")])
    assert stop.value.code == 2


def test_the_catalogs_guide_documents_every_typed_column():
    from synthesis.store import COLUMNS, TEXT_COLUMNS

    guide = (ROOT / "docs" / "guides" / "catalogs.md").read_text()
    section = guide[guide.index("## Catalog store, queries and builds on a cluster"):]
    table = [line.split(" | ") for line in section.splitlines() if line.startswith("| `")]
    assert [(c.strip("| `"), t, d.rstrip(" |")) for c, t, d in table] == list(COLUMNS)
    assert all(f"`{name}`" in section for name, _ in TEXT_COLUMNS)


# random conditions of the grammar as token lists, read twice: as a --where by the store, and as the same
# tokens in Python syntax by Python's own parser (NOT > AND > OR in both), evaluated over catalog.json
_VALUES = {
    "nonzeros": list(range(5, 13)), "gear_wheels": list(range(3, 17)), "motors_on_moving_links": [0, 1, 2, 3],
    "family": ["g4", "g3s", "g3e", "g2s2", "g2se", "g5"], "least_coupled": [True, False],
}
_PYTHON = {"AND": "and", "OR": "or", "NOT": "not", "=": "==", "<>": "!=", "true": "True", "false": "False"}


def _conditions():
    from hypothesis import strategies as st

    def leaf(column):
        values = _VALUES[column]
        ops = ["=", "!=", "<>"] if isinstance(values[0], (str, bool)) else ["=", "!=", "<", "<=", ">", ">="]
        literal = st.sampled_from(values).map(lambda v: f"'{v}'" if isinstance(v, str) else str(v).lower())
        return st.tuples(st.just(column), st.sampled_from(ops), literal).map(list)

    leaves = st.sampled_from(sorted(_VALUES)).flatmap(leaf)
    return st.recursive(leaves, lambda children: st.one_of(
        st.tuples(children, st.sampled_from(["AND", "OR"]), children).map(lambda t: t[0] + [t[1]] + t[2]),
        children.map(lambda c: ["NOT"] + c),
        children.map(lambda c: ["("] + c + [")"]),
    ), max_leaves=6)


@pytest.mark.slow
def test_random_conditions_select_what_python_selects(three):
    from hypothesis import given, settings

    entries = _entries(three)

    @settings(max_examples=80, deadline=None)
    @given(_conditions())
    def check(tokens):
        where = " ".join(tokens)
        python = " ".join(f"e[{t!r}]" if t in _VALUES else _PYTHON.get(t, t) for t in tokens)
        expected = [e["name"] for e in entries if eval(python, {}, {"e": e})]  # noqa: S307 - our own tokens
        assert [r["name"] for r in query(three, where, columns=["name"])] == expected, where

    check()
