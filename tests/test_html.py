"""The notebooks' rich display: tables escaped, a Simulation and its records shown."""

from tetrisdrag import Params, Simulation
from tetrisdrag._html import fields, table


def test_cells_are_escaped():
    html = table([("<b>", "a & b")], header=["x<y"], caption="c>d")
    assert "<b>" not in html.replace("<b>c&gt;d</b>", "")
    assert "&lt;b&gt;" in html and "a &amp; b" in html and "x&lt;y" in html


def test_a_simulation_shows_its_parameters_and_progress():
    sim = Simulation(Params(W=64, H0=40, D=4, seed=3, shape="disk", drive="1:2"))
    before = sim._repr_html_()
    assert "64 x" in before and "disk" in before and "1:2" in before
    assert "steps done</td><td>0<" in before and "h_s" not in before
    records = sim.run()
    after = sim._repr_html_()
    assert f"steps done</td><td>{sim.k} (finished)" in after
    assert f"F={records.F[-1]}" in after and "h_s" in after


def test_records_show_their_first_and_last_steps():
    sim = Simulation(Params(W=64, H0=40, D=4, seed=3))
    records = sim.run()
    html = records._repr_html_()
    assert f"{len(records)} steps" in html and html.count("<tr>") == 1 + 7
    first, last = records[0], records[len(records) - 1]
    assert f"<td>{first.F}</td>" in html and f"<td>{last.z}</td>" in html
    assert "<td>...</td>" in html


def test_fields_is_a_two_column_table():
    assert fields([("a", 1)]).count("<td>") == 2
