"""synthesis.design.output: the printed tables read back against the designs' own numbers (issue 26).

The designs are the one-joint search of test_mutants_design_rank (g2-1, four exact designs); every cell
printed is compared with the value the Design holds, formatted as the column's heading says (an exact
total, decimals to 4 significant digits), so a wrong column, a lost row or a swapped mark shows.
"""

from __future__ import annotations

import json
import re
import tomllib

import pytest
import sympy

from synthesis.design.output import DesignResult, plot_pareto, write_design_folder
from synthesis.design.rank import Rejection, search_designs
from test_mutants_design import requirement

ONE_JOINT = dict(box="[10]", speed="[2]", max_speed="20", head="dof = 1", stages=2)
HEAD = ["rank", "pattern", "total N m", "total (float) N m", "largest N m", "motor speeds rad/s", "gears",
        "largest gear", "moving", "non-zeros", "fail-safe", "Pareto", "gearbox kg", "pattern front"]


@pytest.fixture(scope="module")
def result():
    r = requirement(**ONE_JOINT)
    designs, _ = search_designs(r)
    return DesignResult(r, tuple(designs), (Rejection("g9-9", "no train & 50 % of it"),), objective="total")


def cells(d) -> list[str]:
    """The row a design should print, from its own numbers (the headings' units and precision)."""
    return [str(d.rank), d.pattern, str(d.total), f"{float(d.total):.4g}", f"{float(d.largest):.4g}",
            ", ".join(f"{float(v):.4g}" for v in d.motor_speeds), str(d.gears), str(d.largest_gear),
            str(d.moving_actuators), str(d.nonzeros), "yes" if d.failsafe else "no", "*" if d.pareto else "",
            f"{d.gearbox_mass:.3g}", "*" if d.pattern_front else ""]


def test_text_table_rows_are_the_designs_numbers(result):
    """to_text(top=2): the heading, one row per shown design whose columns (split at the column starts of the
    heading) are the design's own numbers, the count of designs not shown with the --top that shows them, design
    1's teeth from its spec and its limits, the legend, and the rejected pattern with its reason.  Catches a
    column dropped or swapped, top ignored, and the hidden count off by one."""
    text = result.to_text(top=2)
    lines = text.splitlines()
    starts = [lines[0].index(h) for h in HEAD]
    assert [lines[0][a:b].strip() for a, b in zip(starts, starts[1:] + [None])] == HEAD
    for line, d in zip(lines[1:3], result.designs):
        row = [line[a:b].strip() for a, b in zip(starts, starts[1:] + [None])]
        assert row == cells(d)
    n = len(result.designs)
    assert lines[3] == f"... and {n - 2} more: --top {n} or --format json"
    best = result.designs[0]
    teeth = tomllib.loads(best.spec)["teeth"]
    assert lines[4] == f"design 1 ({best.pattern}): teeth " + ", ".join(f"{w} = {t}" for w, t in teeth.items())
    assert lines[5].startswith("design 1 drive limits: xi_hat_1 = ") and str(best.actuator_limits[1]) in lines[5]
    assert "legend:" in lines and "rejected g9-9: no train & 50 % of it" in lines
    assert "gear table of design 1 (g2-1):" in lines and "gear table of design 2 (g2-1):" in lines
    assert "gear table of design 3 (g2-1):" not in lines


def test_text_without_top_shows_every_design_and_no_hidden_line(result):
    """to_text() shows all designs, so no "... and N more" line."""
    text = result.to_text()
    assert "more: --top" not in text
    assert sum(1 for line in text.splitlines() if re.match(r"\d+ +g2-1 ", line)) == len(result.designs)


def test_no_design_says_so(result):
    """Without designs: the one line saying so, no legend, the rejections still listed; feasible is False."""
    empty = DesignResult(result.requirement, (), result.rejected)
    assert empty.to_text() == "no design meets the requirement with any pattern\nrejected g9-9: no train & 50 % of it\n"
    assert not empty.feasible and result.feasible


def test_markdown_table_rows_are_the_designs_numbers(result):
    """to_markdown(top=3): a heading row, the |---| rule of 14 columns, one row per shown design (cells as above), the
    rejected patterns, and one gear table per shown design.  Catches the rule miscounted and top ignored."""
    md = result.to_markdown(top=3).splitlines()
    assert md[0] == "| " + " | ".join(HEAD) + " |" and md[1] == "|" + "---|" * 14
    for line, d in zip(md[2:5], result.designs):
        assert line == "| " + " | ".join(cells(d)) + " |"
    assert md[5] == "" and md[6] == "Rejected patterns:" and "- g9-9: no train & 50 % of it" in md
    assert sum(1 for line in md if line.startswith("### Gear table of design ")) == 3


def test_latex_report_escapes_and_lists_the_exact_totals(result):
    """to_latex(top=1): a standalone document, a 13-column table with one body row (design 1's numbers), the exact
    total as LaTeX of the rational, the rejected reason with & and % escaped, and the pictures named.  Catches a
    missing picture, an unescaped reason and top ignored."""
    d = result.designs[0]
    tex = result.to_latex(top=1, pictures={"pareto": "pareto.pdf", 1: "01-g2-1-drawing.pdf"})
    assert tex.startswith("\\documentclass") and tex.endswith("\\end{document}\n")
    assert "\\begin{tabular}{" + "l" * 13 + "}" in tex
    row = " & ".join([cells(d)[0], cells(d)[1]] + cells(d)[3:]) + r" \\"
    assert row in tex and "\n2 & g2-1" not in tex
    assert f"\\item design 1 (g2-1): $\\displaystyle \\sum_j \\hat\\xi_j = {sympy.latex(d.total)}$ N\\,m" in tex
    assert "\\item g9-9: no train \\& 50 \\% of it" in tex
    assert "{pareto.pdf}" in tex and "{01-g2-1-drawing.pdf}" in tex and "Ranked by the objective (total)" in tex
    bare = result.to_latex(top=1)
    assert "includegraphics" not in bare and "\\subsection*{Design 1: g2-1}" in bare


def test_json_has_the_requirement_objective_designs_and_rejections(result):
    """to_dict: the requirement's JSON with the objective added, each design's dict, the rejections (JSON contract)."""
    data = json.loads(json.dumps(result.to_dict()))
    assert data["requirement"] == {**result.requirement.to_dict(), "objective": "total"}
    assert [x["rank"] for x in data["designs"]] == [d.rank for d in result.designs]
    assert data["rejected"] == [{"pattern": "g9-9", "reason": "no train & 50 % of it"}]


def test_the_pareto_plot_has_one_marker_per_design_and_a_mass_label_each(result):
    """plot_pareto: every design a point at (gears, total) (front points filled), a "#rank: mass kg" label each,
    labelled axes.  Catches designs left out of the scatter and labels lost."""
    fig = plot_pareto(result)
    (ax,) = fig.axes
    points = sorted(tuple(map(float, p)) for c in ax.collections for p in c.get_offsets())
    assert points == sorted((float(d.gears), float(d.total)) for d in result.designs)
    labels = sorted(t.get_text() for t in ax.texts)
    assert labels == sorted(f"#{d.rank}: {d.gearbox_mass:.3g} kg" for d in result.designs)
    assert "wheels" in ax.get_xlabel() and "N m" in ax.get_ylabel() and ax.get_legend() is not None


def test_the_design_folder_holds_each_product(result, tmp_path):
    """write_design_folder(top=1, pdf=False): designs.md and design.json are the result's Markdown and JSON, the
    Pareto plot and design 1's drawing as SVG, design 1's spec with the requirement's box as [requirements]
    (re-read by the spec reader), its report folder (k = n + 1), and nothing for design 2.  Catches a file
    missing, the spec without its box and top ignored."""
    from synthesis.spec import load_spec
    out = tmp_path / "designs"
    write_design_folder(result, out, top=1, pdf=False)
    assert (out / "designs.md").read_text() == result.to_markdown()
    assert json.loads((out / "design.json").read_text()) == json.loads(json.dumps(result.to_dict()))
    assert (out / "pareto.svg").read_text().lstrip().startswith(("<?xml", "<svg"))
    assert (out / "01-g2-1-drawing.svg").exists() and (out / "01-g2-1-report").is_dir()
    spec = (out / "01-g2-1.toml").read_text()
    assert spec.startswith(result.designs[0].spec) and tomllib.loads(spec)["requirements"] == {"box": [10]}
    assert load_spec(out / "01-g2-1.toml").numeric_structure_matrix() == result.designs[0].structure_matrix
    tex = (out / "designs.tex").read_text()
    assert not list(out.glob("02-*")) and "\\subsection*{Design 1: g2-1}" in tex and "Design 2:" not in tex
    assert "design 1: g2-1" in (out / "01-g2-1-drawing.svg").read_text()  # the drawing's title
    assert ("{01-g2-1-drawing.pdf}" in tex) == (out / "01-g2-1-drawing.pdf").exists()


def test_a_folder_for_k_above_n_plus_1_has_specs_without_reports(tmp_path):
    """One joint, three drives: a report needs k = n + 1, so the folder holds design 1's spec but no report."""
    r = requirement(box="[10]", speed="[1]", max_speed="20", head="dof = 1\ndrives = 3")
    designs, _ = search_designs(r)
    out = write_design_folder(DesignResult(r, tuple(designs), ()), tmp_path / "d", top=1, pdf=False)
    assert (out / f"01-{designs[0].pattern}.toml").exists() and not list(out.glob("*-report"))


def test_text_details_one_more_two_rejections_and_no_trailing_blanks(result):
    """top = n − 1 hides exactly one design ("... and 1 more"); two rejections give two lines; a design off its pattern's
    front (an empty last cell) leaves no trailing blanks; design 1's limits line lists each ξ̂_j in N m, "; "
    apart.  Catches the hidden count's bound, the rejections joined by anything but nothing, rows stripped on
    the left, and the limits' unit or separator changed."""
    import dataclasses
    from synthesis.messages import quantity
    n = len(result.designs)
    two = dataclasses.replace(result, rejected=result.rejected + (Rejection("g9-8", "another"),),
                              designs=(dataclasses.replace(result.designs[0], pattern_front=False),) + result.designs[1:])
    lines = two.to_text(top=n - 1).splitlines()
    assert f"... and 1 more: --top {n} or --format json" in lines
    assert "rejected g9-9: no train & 50 % of it" in lines and "rejected g9-8: another" in lines
    assert all(line == line.rstrip() for line in lines)
    best = two.designs[0]
    assert ("design 1 drive limits: " + "; ".join(f"xi_hat_{j} = {quantity(x, 'N m')}" for j, x in
                                                  enumerate(best.actuator_limits, 1))) in lines


def test_latex_column_headings(result):
    """The LaTeX table's heading row names each column with its unit (the text table's columns but the exact total)."""
    head = ["rank", "pattern", r"$\sum\hat\xi_j$ [N\,m]", r"$\max\hat\xi_j$ [N\,m]", "motor speeds [rad/s]", "wheels",
            "largest gear", "moving", "non-zeros", "fail-safe", "Pareto", "gearbox [kg]", "pattern front"]
    assert " & ".join(head) + r" \\ \hline" in result.to_latex().splitlines()


def test_the_folder_json_is_indented_utf8_and_the_plot_is_named_when_converted(result, tmp_path):
    """design.json is indented by two spaces and keeps non-ASCII text as is (a reason "τ → ∞"); designs.tex includes
    pareto.pdf exactly when the SVG was converted to it.  Catches the JSON flattened or escaped and the plot's
    picture key lost."""
    import dataclasses
    out = tmp_path / "f"
    write_design_folder(dataclasses.replace(result, rejected=(Rejection("g9-9", "τ → ∞"),)), out, top=1, pdf=False)
    text = (out / "design.json").read_text(encoding="utf-8")
    assert text.splitlines()[1].startswith('  "') and not text.splitlines()[1].startswith('   ')
    assert "→" in text and "\\u2192" not in text
    assert ("{pareto.pdf}" in (out / "designs.tex").read_text()) == (out / "pareto.pdf").exists()


def test_latex_environments_balance_and_sections_are_named(result):
    """The LaTeX report is well formed: every \\begin{env} has its \\end{env} in order (a stack), and it has the title
    section, the exact totals, the rejected patterns, the Pareto fronts (with a picture) and one section per
    shown design.  Catches a command mangled (\\eND{TABULAR}) or a section dropped."""
    import re
    tex = result.to_latex(top=2, pictures={"pareto": "pareto.pdf", 1: "d1.pdf"})
    stack = []
    for kind, env in re.findall(r"\\(begin|end)\{(\w+\*?)\}", tex):
        if kind == "begin":
            stack.append(env)
        else:
            assert stack and stack.pop() == env
    assert not stack
    assert tex.count("\\begin{") == tex.count("\\end{") and "\\usepackage{amsmath,graphicx}" in tex
    for title in ("\\section*{Designs from the requirement}", "\\subsection*{Exact totals}", "\\subsection*{Rejected patterns}",
                  "\\subsection*{Pareto fronts}", "\\subsection*{Design 1: g2-1}", "\\subsection*{Design 2: g2-1}"):
        assert title in tex
    assert tex.count("\\item design ") == 2 and tex.count("\\clearpage") == 2


def test_the_pareto_plot_fills_the_front_and_labels_upward(result):
    """With design 1 off its pattern's front: the pattern has a filled scatter (the front, facecolour = edgecolour) and a
    hollow one, legend entries "g2-1 (front)" and "g2-1", integer ticks for wheels, a grid, the axis titles with
    their units, and each pattern's mass labels stepping upward (DESIGN: the designs of a pattern lie close).
    Catches the front split inverted, the markers unfilled or unlabelled, and the labels stacked on each other."""
    import dataclasses
    import numpy as np
    from matplotlib.ticker import MaxNLocator
    off = dataclasses.replace(result, designs=(dataclasses.replace(result.designs[0], pattern_front=False),) + result.designs[1:])
    fig = plot_pareto(off)
    (ax,) = fig.axes
    front, rest = ax.collections
    assert len(front.get_offsets()) == len(off.designs) - 1 and len(rest.get_offsets()) == 1
    assert np.allclose(front.get_facecolors()[0], front.get_edgecolors()[0])
    assert len(rest.get_facecolors()) == 0 or rest.get_facecolors()[0][3] == 0  # "none": no face drawn
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["g2-1 (front)", "g2-1"]
    assert isinstance(ax.xaxis.get_major_locator(), MaxNLocator) and ax.xaxis.get_major_locator()._integer
    assert ax.xaxis.get_gridlines()[0].get_visible()
    assert ax.get_xlabel() == "wheels (number of gears)" and ax.get_ylabel() == r"total rating $\sum_j \hat\xi_j$ [N m]"
    offsets = [t.xyann[1] for t in ax.texts]
    assert offsets == sorted(offsets) and len(set(offsets)) == len(offsets)


def test_rows_show_each_cell_kind_and_the_gear_tables_their_form(result):
    """A design that is fail-safe, one without a gear table, one with float limits (the end-effector form) and one off
    its pattern's front print "yes", "-" for the mass, "-" for the exact total and an empty front mark; the text
    report appends each shown design's gear table as text, the Markdown one as Markdown; two rejections are two
    Markdown items.  Catches a cell's branch inverted and the gear tables printed in the other form."""
    import dataclasses
    d1, d2, d3, d4 = result.designs[:4]
    odd = dataclasses.replace(result, designs=(
        dataclasses.replace(d1, failsafe=True), dataclasses.replace(d2, gear_table=None),
        dataclasses.replace(d3, actuator_limits=(0.5, 0.25)), dataclasses.replace(d4, pattern_front=False)),
        rejected=result.rejected + (Rejection("g9-8", "another"),))
    md = odd.to_markdown().splitlines()
    rows = [line.split(" | ") for line in md[2:6]]
    assert rows[0][10] == "yes" and rows[1][12] == "-" and rows[2][2] == "-" and rows[2][3] == "0.75"
    assert rows[3][13] == " |" and rows[0][13] == "* |"
    assert "- g9-9: no train & 50 % of it" in md and "- g9-8: another" in md
    text = odd.to_text()
    assert f"\ngear table of design 1 (g2-1):\n{d1.gear_table.to_text()}" in text
    assert f"\n### Gear table of design 1 (g2-1)\n\n{d1.gear_table.to_markdown()}" in odd.to_markdown()
    assert "gear table of design 2" not in text
    tex = odd.to_latex(top=4)
    assert "\\item g9-9: no train \\& 50 \\% of it\n\\item g9-8: another\n" in tex
    assert tex.count("\\item design ") == 4 and "\\subsection*{Design 3: g2-1}" in tex  # design 2 has no table
    assert "\n1 & g2-1 & " in tex and "\n2 & g2-1 & " in tex and " \\\\\n2 & g2-1" in tex
    bare = dataclasses.replace(result, rejected=(), designs=())
    assert "Rejected patterns" not in bare.to_latex() and "Exact totals" not in bare.to_latex()


def test_latex_sections_follow_each_other_without_stray_text(result):
    """Each part of the LaTeX report follows the previous one directly: the title section right after
    \\begin{document}, the exact totals right after the table, one \\item line per design, the rejected patterns right
    after the totals; without designs or rejections the table is followed by \\end{document} alone.  Catches text
    put between the parts, and an empty section's placeholder."""
    import dataclasses
    tex = result.to_latex(top=2)
    assert "\\usepackage{amsmath,graphicx}\n\\begin{document}\n\\section*{Designs from the requirement}\nRanked by" in tex
    assert "\\end{tabular}}\\end{center}\n\n\\subsection*{Exact totals}\n\\begin{itemize}\\setlength{\\itemsep}{1ex}\n\\item design 1" in tex
    assert " N\\,m\n\\item design 2 " in tex and " N\\,m\n\\end{itemize}\n\\subsection*{Rejected patterns}\n\\begin{itemize}\n\\item g9-9" in tex
    bare = dataclasses.replace(result, rejected=(), designs=()).to_latex()
    assert bare.endswith("\\end{tabular}}\\end{center}\n\n\\end{document}\n")
