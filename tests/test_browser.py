"""The catalog browser (synthesis.browser), driven in a real headless Chromium (Debian's chromium and
chromium-driver, installed by scripts/setup.sh) over copies of the committed 3- and 4-DOF catalogs."""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.select import Select
from selenium.webdriver.support.wait import WebDriverWait

from synthesis.browser import write_browser
from synthesis.cli import main
from synthesis.io import InputError, check_output_folder

ROOT = Path(__file__).resolve().parents[1]
FLAGS = ("--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
         "--disable-component-update --disable-sync --window-size=1400,1000").split()


def digest(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def catalogs(tmp_path_factory):
    """Copies of the committed catalogs (without their PDFs) with the page written into them."""
    out = {}
    for dof in (3, 4):
        folder = tmp_path_factory.mktemp("c") / f"{dof}dof"
        shutil.copytree(ROOT / "catalogs" / f"{dof}dof", folder, ignore=shutil.ignore_patterns("*.pdf", "browser", "index.html"))
        write_browser(folder)
        out[dof] = folder
    return out


@pytest.fixture(scope="module")
def chromium(tmp_path_factory):
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={tmp_path_factory.mktemp('profile')}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    yield driver
    driver.quit()


def wait(driver, seconds: float) -> WebDriverWait:
    """A wait that polls every 50 ms (WebDriver's default is every 500 ms: most of this module's wall time)."""
    return WebDriverWait(driver, seconds, poll_frequency=0.05)


def load(driver, url: str) -> None:
    driver.get("about:blank")
    driver.get(url)
    wait(driver, 20).until(lambda d: d.execute_script("return document.body.dataset.ready === '1'"))


def count_text(driver) -> str:
    return driver.find_element(By.ID, "count").text


def wait_count(driver, n: int, of: int) -> None:
    wait(driver, 10).until(lambda d: count_text(d).startswith(f"{n:,} of {of:,} entries"))


def rows(driver) -> list[str]:
    """The listed entries' names, read in one script call: the list may be redrawn between two WebDriver
    calls (a sort or filter still settling), and an element found before a redraw is stale after it."""
    return driver.execute_script("return [...document.querySelectorAll('#list tbody tr')].map(r => r.dataset.name)")


def severe(driver) -> list[str]:
    return [m["message"] for m in driver.get_log("browser") if m["level"] == "SEVERE"]


@pytest.mark.parametrize("dof, family, ground", [(3, "g2s2", "g4"), (4, "2.2.1.0", "5.0.0.0")])
@pytest.mark.slow
def test_filter_open_and_share_a_view(catalogs, chromium, dof, family, ground):
    d = chromium
    entries = json.loads((catalogs[dof] / "catalog.json").read_text())["entries"]
    load(d, (catalogs[dof] / "index.html").as_uri())
    assert severe(d) == []
    assert count_text(d).startswith(f"{len(entries):,} of {len(entries):,} entries")
    assert all(u.startswith("file://") for u in d.execute_script(
        "return [...document.querySelectorAll('script[src], link[href], img[src]')].map(e => e.src || e.href)"))

    # family, then "no motors on moving links": the counts of catalog.json
    Select(d.find_element(By.ID, "f-family")).select_by_value(family)
    in_family = [e for e in entries if e["family"] == family]
    wait_count(d, len(in_family), len(entries))
    motors = {o.get_attribute("value"): o.text for o in Select(d.find_element(By.ID, "f-motors")).options}
    for value, text in motors.items():
        if value:
            assert text.endswith(f"({sum(1 for e in in_family if e['motors_on_moving_links'] == int(value))})")
    Select(d.find_element(By.ID, "f-motors")).select_by_value("0")
    expected = [e["name"] for e in in_family if e["motors_on_moving_links"] == 0]
    wait_count(d, len(expected), len(entries))
    assert rows(d) == expected[:50]
    assert "family=" + family in d.current_url and "motors=0" in d.current_url

    # the family whose motors all sit on the ground: a list to open an entry from, sorted by gear wheels
    Select(d.find_element(By.ID, "f-family")).select_by_value(ground)
    grounded = [e for e in entries if e["family"] == ground and e["motors_on_moving_links"] == 0]
    assert grounded
    wait_count(d, len(grounded), len(entries))
    d.find_element(By.XPATH, "//th/button[text()='Gear wheels']").click()
    by_gears = [e["name"] for e in sorted(grounded, key=lambda e: e["gear_wheels"])]  # stable: catalog order
    wait(d, 10).until(lambda d: rows(d) == by_gears[:50])

    # open one with the keyboard: Tab to its link (a visible focus ring), Enter; its heading takes the focus
    first = d.find_element(By.CSS_SELECTOR, "#list tbody a.entry")
    name = first.text
    d.find_element(By.CSS_SELECTOR, "#list tbody input[type=checkbox]").send_keys(Keys.TAB)
    assert d.execute_script("return document.activeElement.textContent") == name
    assert d.execute_script("return getComputedStyle(document.activeElement).outlineStyle") == "solid"
    d.switch_to.active_element.send_keys(Keys.ENTER)
    wait(d, 10).until(lambda d: d.execute_script("return document.activeElement.id") == "h-" + name)
    view = d.find_element(By.ID, "view")
    assert len(view.find_elements(By.CSS_SELECTOR, ".katex")) >= 4  # A, A(N), the boundary, the where block
    assert view.find_elements(By.CSS_SELECTOR, ".tex-error") == []
    shown = view.text  # read once: WebDriver's visible text of the rendered KaTeX takes seconds a read
    assert "\\begin" not in shown and "\\frac" not in shown  # rendered, not raw TeX
    wait(d, 10).until(lambda d: d.execute_script(  # KaTeX's own fonts, from the folder
        "return [...document.fonts].some(f => f.family.startsWith('KaTeX') && f.status === 'loaded')"))
    alts = [img.get_attribute("alt") for img in view.find_elements(By.TAG_NAME, "img")]
    assert len(alts) == 2 and all(name in a for a in alts)
    entry = next(e for e in entries if e["name"] == name)
    assert entry["failsafe"]["note"] + "." in shown
    links = {a.text: a.get_attribute("href") for a in view.find_elements(By.CSS_SELECTOR, ".links a")}
    row = json.loads(Path(links["JSON row"].removeprefix("file://")).read_text())
    assert row == entry
    assert Path(links["LaTeX"].removeprefix("file://")).read_text().startswith("\\subsection*")

    # a second entry side by side
    d.find_elements(By.CSS_SELECTOR, "#list tbody input[type=checkbox]")[1].click()
    wait(d, 10).until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#view article")) == 2)
    left, right = (a.rect for a in d.find_elements(By.CSS_SELECTOR, "#view article"))
    assert left["y"] == right["y"] and left["x"] < right["x"]
    assert severe(d) == []

    # at 200 % zoom (half the CSS width) the page reflows: no sideways scrolling, the entries stacked
    d.set_window_size(700, 1000)
    wait(d, 10).until(lambda d: d.execute_script(
        "return document.documentElement.scrollWidth <= document.documentElement.clientWidth"))
    left, right = (a.rect for a in d.find_elements(By.CSS_SELECTOR, "#view article"))
    assert left["x"] == right["x"] and left["y"] < right["y"]
    d.set_window_size(1400, 1000)

    # the shared URL reloads the same view
    url, shown, count = d.current_url, rows(d), count_text(d)
    opened = [a.get_attribute("aria-labelledby") for a in d.find_elements(By.CSS_SELECTOR, "#view article")]
    load(d, url)
    wait(d, 10).until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#view article")) == 2)
    assert (rows(d), count_text(d)) == (shown, count)
    assert [a.get_attribute("aria-labelledby") for a in d.find_elements(By.CSS_SELECTOR, "#view article")] == opened
    assert Select(d.find_element(By.ID, "f-family")).first_selected_option.get_attribute("value") == ground
    assert d.find_element(By.XPATH, "//th[button[text()='Gear wheels']]").get_attribute("aria-sort") == "ascending"


@pytest.mark.slow
def test_pages_of_the_4dof_list(catalogs, chromium):
    d = chromium
    entries = json.loads((catalogs[4] / "catalog.json").read_text())["entries"]
    load(d, (catalogs[4] / "index.html").as_uri() + "#page=3")
    assert rows(d) == [e["name"] for e in entries[100:150]]
    least = [e["name"] for e in entries if e["least_coupled"]]
    Select(d.find_element(By.ID, "f-least")).select_by_value("yes")
    wait_count(d, len(least), len(entries))
    assert rows(d) == least  # a filter goes back to page 1
    # only the chunks of the open entries are loaded
    load(d, (catalogs[4] / "index.html").as_uri() + f"#open={entries[200]['name']}")
    wait(d, 10).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#view article .katex"))
    chunks = [u for u in d.execute_script("return [...document.scripts].map(s => s.src)")
              if "/browser/data/" in u and not u.endswith("/index.js")]
    assert [u.split("/browser/data/")[1] for u in chunks] == [f"{entries[200]['family']}/0.js"]


def test_same_folder_same_bytes_and_a_rebuild_accepts_it(tmp_path):
    folder = tmp_path / "2dof"
    shutil.copytree(ROOT / "catalogs" / "2dof", folder, ignore=shutil.ignore_patterns("browser", "index.html"))
    write_browser(folder)
    first = digest(folder)
    write_browser(folder)
    assert digest(folder) == first
    assert sorted(p.name for p in folder.iterdir() if p.name.startswith(".")) == [".synthesis-manifest.json"]
    check_output_folder(folder)  # every file of the page is in the manifest


def test_without_katex_one_clear_error(tmp_path, monkeypatch):
    folder = tmp_path / "2dof"
    shutil.copytree(ROOT / "catalogs" / "2dof", folder, ignore=shutil.ignore_patterns("browser", "index.html"))
    monkeypatch.setenv("SYNTHESIS_KATEX", str(tmp_path / "nowhere"))
    with pytest.raises(InputError, match="KaTeX not found"):
        write_browser(folder)
    assert not (folder / "index.html").exists()


def test_cli_catalog_browse(tmp_path, capsys):
    folder = tmp_path / "2dof"
    shutil.copytree(ROOT / "catalogs" / "2dof", folder, ignore=shutil.ignore_patterns("browser", "index.html"))
    assert main(["catalog", "browse", str(folder)]) == 0
    assert capsys.readouterr().out == f"{folder / 'index.html'}\n"
    assert main(["catalog", "browse", str(tmp_path / "none")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    with pytest.raises(SystemExit) as stop:
        main(["catalog", "--dof", "2"])
    assert stop.value.code == 2
    assert "required to build a catalog: --dof, --out" in capsys.readouterr().err
