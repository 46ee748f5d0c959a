"""The dashboard in headless Chromium against a live server with real runs.

Each page must load without console errors, uncaught exceptions or failed requests, ask nothing of
any host but the server, and draw its plots from the API's data (the chart elements carry the number
of points they were given; their canvases must hold coloured pixels). A screenshot of every page is
kept in test-artifacts/dashboard/.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

from tests.dashboard.conftest import (
    CANCEL,
    LIVE,
    SWEEP_RATES,
    LiveServer,
    PageLog,
    Runs,
    browser_missing,
    wait_for,
)

pytestmark = pytest.mark.skipif(browser_missing() is not None, reason=browser_missing() or "")

RUN_CHARTS = (
    "chart-errors",
    "chart-timeline",
    "chart-rates-xy",
    "chart-rates-z",
    "chart-interval-errors",
    "chart-interval-pulses",
    "chart-locus",
)
INK = "id => window.spinaxisCharts.inkCount(document.getElementById(id))"
XSCALE = "id => window.spinaxisCharts.xScale(document.getElementById(id))"
CHART = "id => { const d = document.getElementById(id).dataset; return [d.rendered, +d.points, +d.finite]; }"


def _open(pg: Any, live: LiveServer, path: str, *, loaded: str = "true", timeout_ms: float = 30_000) -> None:
    pg.goto(live.base_url + path)
    pg.wait_for_selector("body[data-loaded]", state="attached", timeout=timeout_ms)
    assert pg.get_attribute("body", "data-loaded") == loaded, pg.inner_text("main")


def _clean(log: PageLog, live: LiveServer, *, expected: tuple[str, ...] = ()) -> None:
    """No errors but the ``expected`` ones (substrings), and every request went to the server."""
    errors = [e for e in log.errors if not any(x in e for x in expected)]
    assert errors == [], errors
    foreign = [u for u in log.requests if not (u.startswith(live.base_url + "/") or u.startswith("data:"))]
    assert foreign == [], foreign


def _assert_chart(pg: Any, chart_id: str, min_points: int = 2, min_ink: int = 150) -> int:
    rendered, points, finite = pg.evaluate(CHART, chart_id)
    assert rendered == "true", chart_id
    assert points >= min_points and finite > 0, (chart_id, points, finite)
    ink = pg.evaluate(INK, chart_id)
    assert ink >= min_ink, (chart_id, ink)
    return int(points)


def _error_text(run: dict[str, Any]) -> str:
    """A failed run's error as the sweep page shows it."""
    return f"{run['error']['title']}: {run['error']['detail']}"


def _shot(pg: Any, artifacts: Path, name: str) -> None:
    pg.screenshot(path=str(artifacts / name), full_page=True)


def test_home_lists_runs_and_launches_a_preset(
    page: tuple[Any, PageLog], live_server: LiveServer, runs: Runs, sweep: str, artifacts: Path
) -> None:
    pg, log = page
    _open(pg, live_server, "/")
    pg.wait_for_selector("#launch-form[data-ready]", state="attached")
    for run_id in (runs.scan, runs.free, runs.acquisition):
        row = pg.locator(f'tr[data-run-id="{run_id}"]')
        assert row.get_attribute("data-state") == "succeeded"
    # Key metrics come from GET /v1/runs/{id}/metrics (column 8: control intervals).
    cells = f'tr[data-run-id="{runs.scan}"] td'
    pg.wait_for_selector(f'{cells}:nth-child(8):text-is("4")')
    metrics = live_server.client.get(f"/v1/runs/{runs.scan}/metrics").json()["metrics"]
    assert pg.inner_text(f"{cells}:nth-child(6)") == f"{metrics['final_pointing_error_deg']:.4g}°"
    # The sweeps (GET /v1/sweeps): the finished sweep, its members and its failure, linked to its page.
    assert pg.locator("#sweeps-section").is_visible()
    sweep_row = pg.locator(f'#sweeps-table tr[data-sweep-id="{sweep}"]')
    assert sweep_row.count() == 1
    assert "4 (1 failed)" in sweep_row.inner_text() and "4 / 4" in sweep_row.inner_text()
    assert sweep_row.locator("a").get_attribute("href") == f"/sweeps/{sweep}"
    presets = pg.locator("#preset option").all_inner_texts()
    assert {"gg-free-spin", "celestial-scan", "sun-acquisition"} <= {p.split(" ")[0] for p in presets}
    _shot(pg, artifacts, "home.png")

    # Launch a preset with overrides: the page follows the new run and draws it.
    pg.select_option("#preset", "gg-free-spin")
    pg.fill("#duration", "900")
    pg.fill("#extra", "telemetry.sample_interval_s = 2")
    with pg.expect_navigation(url=f"{live_server.base_url}/runs/run_*"):
        pg.click("#launch-button")
    pg.wait_for_selector("body[data-loaded]", state="attached", timeout=30_000)
    run_id = pg.url.rsplit("/", 1)[1]
    run = live_server.run(run_id)
    assert run["preset"] == "gg-free-spin" and run["state"] == "succeeded"
    assert run["overrides"] == {"duration_s": 900, "telemetry.sample_interval_s": 2}
    assert _assert_chart(pg, "chart-errors") == 451  # 900 s at 2 s
    _clean(log, live_server)


@pytest.mark.usefixtures("runs")
def test_launch_form_shows_the_problem_of_a_bad_override(page: tuple[Any, PageLog], live_server: LiveServer) -> None:
    pg, log = page
    _open(pg, live_server, "/")
    pg.wait_for_selector("#launch-form[data-ready]", state="attached")
    pg.select_option("#preset", "celestial-scan")
    pg.fill("#extra", "control.scan.roll.deadzone_deg = -1")
    pg.click("#launch-button")
    status = pg.locator("#launch-status.error")
    status.wait_for()
    assert "deadzone_deg" in status.inner_text()
    assert pg.url == live_server.base_url + "/"
    # The browser itself logs the 422 answer of POST /v1/runs; nothing else may be wrong.
    _clean(log, live_server, expected=("status of 422",))


def test_run_page_draws_the_papers_figures(
    page: tuple[Any, PageLog], live_server: LiveServer, runs: Runs, artifacts: Path
) -> None:
    pg, log = page
    _open(pg, live_server, f"/runs/{runs.scan}")
    for chart in RUN_CHARTS:
        _assert_chart(pg, chart)
    # Fig. 5 shows what the API sends for its query (decimated: 12001 samples, max_points 3000).
    api = live_server.client.get(
        f"/v1/runs/{runs.scan}/telemetry",
        params={"format": "json", "channels": "delta_x,delta_y,error,ref_error", "max_points": 3000},
    ).json()
    assert api["decimated"] and api["source_points"] == 12001
    assert pg.evaluate(CHART, "chart-errors")[1] == api["points"]
    telemetry = [u for u in log.requests if "/telemetry?" in u]
    assert telemetry and all("max_points=" in u for u in telemetry)
    # Four control intervals, as in the paper; Fig. 7 shows the pulses of the chosen one.
    metrics = live_server.client.get(f"/v1/runs/{runs.scan}/metrics").json()["metrics"]
    assert pg.locator("#interval-select option").count() == metrics["control_interval_count"] == 4
    second = metrics["control_intervals"][1]
    pulses = int(pg.get_attribute("#chart-interval-pulses", "data-pulses") or 0)
    assert pulses == sum(second["pulses"].values()) > 0
    assert pg.locator("#intervals-table tbody tr").count() == 4
    assert pg.locator('#metrics-table tr[data-metric="propellant_kg"]').count() == 1
    assert pg.locator("#acquisition").is_hidden()  # no sun acquisition in this run
    for link in ("#dl-csv", "#dl-json", "#dl-metrics", "#dl-events", "#dl-run"):
        href = pg.get_attribute(link, "href")
        assert href and live_server.client.get(href).status_code == 200, link
    _shot(pg, artifacts, "run-celestial-scan.png")

    # Drag to zoom Fig. 5: the charts of the same time axis follow; a double-click resets them.
    full = pg.evaluate(XSCALE, "chart-rates-z")
    box = pg.locator("#chart-errors .u-over").bounding_box()
    y = box["y"] + box["height"] / 2
    pg.mouse.move(box["x"] + 0.25 * box["width"], y)
    pg.mouse.down()
    pg.mouse.move(box["x"] + 0.5 * box["width"], y, steps=5)
    pg.mouse.up()
    for chart in ("chart-errors", "chart-timeline", "chart-rates-xy", "chart-rates-z"):
        lo, hi = pg.evaluate(XSCALE, chart)
        assert full[0] + 0.2 * (full[1] - full[0]) < lo < hi < full[0] + 0.55 * (full[1] - full[0]), chart
    pg.locator("#chart-errors .u-over").dblclick()
    assert pg.evaluate(XSCALE, "chart-rates-z") == full

    # Another interval: Fig. 7 is redrawn for it.
    pg.select_option("#interval-select", "3")
    pg.locator("#interval-note", has_text="Interval #4").wait_for()
    fourth = metrics["control_intervals"][3]
    pg.wait_for_selector(f'#chart-interval-pulses[data-pulses="{sum(fourth["pulses"].values())}"]', state="attached")
    _assert_chart(pg, "chart-interval-pulses")
    _clean(log, live_server)


def test_run_page_of_a_sun_acquisition_is_fig_4(
    page: tuple[Any, PageLog], live_server: LiveServer, runs: Runs, artifacts: Path
) -> None:
    pg, log = page
    _open(pg, live_server, f"/runs/{runs.acquisition}")
    assert pg.inner_text("#errors h2") == "Sun-pointing errors (Fig. 4)"
    for chart in ("chart-errors", "chart-timeline", "chart-rates-xy", "chart-rates-z", "chart-locus"):
        _assert_chart(pg, chart)
    assert "No control interval" in pg.inner_text("#interval-note")
    assert pg.locator("#interval-picker").is_hidden()
    _shot(pg, artifacts, "run-sun-acquisition.png")
    _clean(log, live_server)


def test_run_page_of_the_mission_shows_every_mode(
    page: tuple[Any, PageLog], live_server: LiveServer, runs: Runs, artifacts: Path
) -> None:
    pg, log = page
    _open(pg, live_server, f"/runs/{runs.mission}")
    assert pg.locator("#acquisition").is_visible()  # Fig. 4 on its own: the run goes on after the acquisition
    for chart in ("chart-acq-errors", "chart-acq-rates", *RUN_CHARTS):
        _assert_chart(pg, chart)
    caption = pg.inner_text("#errors .caption:last-of-type")
    assert "sun acquisition, celestial scan, offset scan" in caption, caption
    # The offset scan points 30 deg off the Sun: the error to the reference axis is shown with the rest.
    legend = pg.locator("#chart-errors .u-legend .u-series", has_text="error to reference")
    assert "u-off" not in (legend.get_attribute("class") or "")
    _shot(pg, artifacts, "run-mission.png")
    _clean(log, live_server)


def test_run_page_of_a_free_spin(
    page: tuple[Any, PageLog], live_server: LiveServer, runs: Runs, artifacts: Path
) -> None:
    pg, log = page
    _open(pg, live_server, f"/runs/{runs.free}")
    assert _assert_chart(pg, "chart-errors") == 601  # not decimated: 600 s at 1 s
    _assert_chart(pg, "chart-locus", min_ink=50)
    assert pg.locator("#intervals-empty").is_visible()
    _shot(pg, artifacts, "run-gg-free-spin.png")
    _clean(log, live_server)


# The run page's progress (None once the bar is gone) and whether the results and the cancel
# button show, read together.
_LIVE_JS = """() => {
    const shown = (el) => el !== null && el.getClientRects().length > 0 && getComputedStyle(el).visibility !== "hidden";
    const bar = document.querySelector("#run-progress .progress");
    return {
        progress: bar === null ? null : Number(bar.getAttribute("aria-valuenow") || 0),
        results_visible: shown(document.querySelector("#results")),
        cancel_visible: shown(document.querySelector("#cancel")),
    };
}"""


@pytest.mark.usefixtures("runs")  # the short runs first: this one keeps the worker busy for seconds
def test_run_page_follows_a_run_live_until_it_finishes(
    page: tuple[Any, PageLog], live_server: LiveServer, artifacts: Path
) -> None:
    pg, log = page
    run_id = live_server.submit(LIVE)
    pg.goto(f"{live_server.base_url}/runs/{run_id}")
    pg.wait_for_selector('body[data-state="running"] #run-progress .progress', timeout=30_000)
    # One read of the page at a time: the bar can go between two reads when the run finishes.
    live = wait_for(lambda: v if (v := pg.evaluate(_LIVE_JS))["progress"] is None or v["progress"] >= 25 else None)
    if live["progress"] is not None:  # still running: the progress bar moves, the figures wait for the results
        assert not live["results_visible"] and live["cancel_visible"]
        _shot(pg, artifacts, "run-live.png")
    pg.wait_for_selector('body[data-loaded="true"]', state="attached", timeout=90_000)
    assert pg.get_attribute("body", "data-state") == "succeeded"
    points = _assert_chart(pg, "chart-errors")
    assert points <= 3000 < live_server.run(run_id)["telemetry"]["samples"]  # decimated by the API
    assert "min/max decimated" in pg.inner_text("#errors")
    _assert_chart(pg, "chart-interval-pulses")
    # Hundreds of control intervals: the table shows the first 50 until asked for all.
    count = live_server.client.get(f"/v1/runs/{run_id}/metrics").json()["metrics"]["control_interval_count"]
    assert count > 50 and pg.locator("#intervals-table tbody tr").count() == 50
    _shot(pg, artifacts, "run-live-finished.png")
    pg.click("#intervals-more")
    assert pg.locator("#intervals-table tbody tr").count() == count
    _clean(log, live_server)


@pytest.mark.usefixtures("runs")
def test_home_shows_progress_and_the_run_page_cancels(
    page: tuple[Any, PageLog], live_server: LiveServer, artifacts: Path
) -> None:
    pg, log = page
    run_id = live_server.submit(CANCEL)
    _open(pg, live_server, "/")
    row = f'tr[data-run-id="{run_id}"]'
    pg.wait_for_selector(f'{row}[data-state="running"] .progress', timeout=30_000)
    bar = pg.locator(f"{row} .progress")
    first = float(bar.get_attribute("aria-valuenow") or 0)
    wait_for(lambda: float(bar.get_attribute("aria-valuenow") or 0) > first, 30.0, 0.05)  # polled every second
    _shot(pg, artifacts, "home-running.png")

    pg.click(f"{row} a")
    pg.wait_for_selector('body[data-state="running"] #cancel:not([hidden])', timeout=30_000)
    pg.click("#cancel")
    pg.wait_for_selector('body[data-state="cancelled"]', state="attached", timeout=30_000)
    assert live_server.run(run_id)["state"] == "cancelled"
    assert pg.locator("#cancel").is_hidden() and pg.locator("#results").is_hidden()
    _clean(log, live_server)


def test_unknown_run_says_so(page: tuple[Any, PageLog], live_server: LiveServer) -> None:
    pg, log = page
    _open(pg, live_server, "/runs/run_00000000000000000000000000")
    assert pg.inner_text("#run-title") == "Run not found"
    assert "No run with id run_00000000000000000000000000" in pg.inner_text("#run-error")
    _clean(log, live_server, expected=("status of 404",))  # the browser logs the API's 404 itself


def test_secular_page_plots_fig_9(page: tuple[Any, PageLog], live_server: LiveServer, artifacts: Path) -> None:
    pg, log = page
    _open(pg, live_server, "/analysis/secular")
    assert _assert_chart(pg, "chart-secular", min_ink=2000) == 181
    assert pg.get_attribute("#chart-secular", "data-series") == "9"
    assert "160 (paper: 160)" in pg.inner_text("#secular-facts")
    assert pg.locator("#zeros-table tbody tr").count() == 9
    _shot(pg, artifacts, "analysis-secular.png")

    pg.fill("#inclination", "60")
    pg.fill("#theta-step", "2")
    pg.click("#secular-form button")
    pg.wait_for_selector('#chart-secular[data-points="91"][data-rendered="true"]', state="attached")
    assert pg.url.endswith("?inclination_deg=60&theta_step_deg=2")
    expected = live_server.client.get("/dashboard/api/secular", params={"inclination_deg": 60}).json()
    facts = pg.inner_text("#secular-facts")
    assert f"computer search\n{expected['maxima_count']}\n" in facts  # the paper's 160 is for 28.5° only
    _assert_chart(pg, "chart-secular", min_ink=2000)
    _clean(log, live_server)


def test_secular_page_reports_a_bad_inclination(page: tuple[Any, PageLog], live_server: LiveServer) -> None:
    pg, log = page
    _open(pg, live_server, "/analysis/secular?inclination_deg=200", loaded="error")
    assert "inclination_deg" in pg.inner_text("#secular-error")
    _clean(log, live_server, expected=("status of 422",))


def test_sweep_page_draws_the_members_of_a_real_sweep(
    page: tuple[Any, PageLog], live_server: LiveServer, sweep: str, artifacts: Path
) -> None:
    pg, log = page
    doc = live_server.sweep(sweep)
    _open(pg, live_server, f"/sweeps/{sweep}")
    assert pg.locator("#sweep-unavailable").is_hidden() and pg.locator("#results").is_visible()
    facts = pg.inner_text("#sweep-facts")
    assert "free-spin rates" in facts and "Members\n4" in facts and "Failed\n1" in facts, facts
    # One aggregates row per metric of GET /v1/sweeps/{id}, counted over the three members that succeeded.
    assert doc["aggregates"] and all(a["count"] == 3 for a in doc["aggregates"].values())
    assert pg.locator("#aggregates-table tbody tr").count() == len(doc["aggregates"])
    # The histogram and the scatter are drawn from runs.csv: four members, three of them with metrics.
    metrics = pg.locator("#hist-metric option").all_inner_texts()
    assert metrics and set(metrics) <= set(doc["aggregates"])
    _assert_chart(pg, "chart-histogram", min_points=1, min_ink=100)
    first = pg.input_value("#hist-metric")  # the first metric that differs between the members
    assert doc["aggregates"][first]["max"] > doc["aggregates"][first]["min"], first
    assert pg.input_value("#scatter-x") == "initial.spin_rate_rpm" and pg.input_value("#scatter-y") == first
    rendered, points, finite = pg.evaluate(CHART, "chart-scatter")
    assert (rendered, points, finite) == ("true", len(SWEEP_RATES) - 1, len(SWEEP_RATES) - 1)  # no failed member
    assert pg.evaluate(INK, "chart-scatter") >= 50
    # The member that diverged is listed with its error, linked to its run.
    failures = pg.locator("#failures-table tbody tr")
    assert failures.count() == 1 and pg.locator("#failures-empty").is_hidden()
    row = failures.first
    assert row.get_attribute("data-member") == str(len(SWEEP_RATES) - 1)
    assert "failed" in row.inner_text() and "max_rate_deg_s" in row.inner_text()
    run_id = row.locator("a").inner_text()
    failed = live_server.run(run_id)
    assert failed["state"] == "failed"
    # Its error, as the sweep's list of failed runs gives it (one request, not one per member).
    assert row.locator("td.error").inner_text() == _error_text(failed)
    listed = [u for u in log.requests if "/v1/runs?" in u]
    assert len(listed) == 1 and f"sweep_id={sweep}" in listed[0] and "state=failed" in listed[0], listed
    assert not [u for u in log.requests if "/v1/runs/run_" in u]
    assert live_server.client.get(str(pg.get_attribute("#dl-csv", "href"))).status_code == 200
    _shot(pg, artifacts, "sweep.png")
    _clean(log, live_server)


def test_sweep_failures_read_every_page(page: tuple[Any, PageLog], live_server: LiveServer, sweep: str) -> None:
    """The failed members' errors come from every page of the sweep's failed runs: here the list
    answers an empty first page with a page token, and the failed member is on the second."""
    pg, log = page
    asked: list[str] = []

    def two_pages(route: Any) -> None:
        url = route.request.url
        asked.append(url)
        if "page_token=" not in url:
            route.fulfill(status=200, content_type="application/json", body='{"runs": [], "next_page_token": "p2"}')
        else:
            route.fulfill(response=route.fetch(url=url.replace("page_token=p2", "")))

    pg.route(re.compile(r".*/v1/runs\?.*"), two_pages)
    _open(pg, live_server, f"/sweeps/{sweep}")
    row = pg.locator("#failures-table tbody tr").first
    run = live_server.run(row.locator("a").inner_text())
    assert row.locator("td.error").inner_text() == _error_text(run)
    assert len(asked) == 2 and "page_token=p2" in asked[1], asked
    assert all(f"sweep_id={sweep}" in u and "state=failed" in u and "page_size=500" in u for u in asked), asked
    _clean(log, live_server)


def test_sweep_failures_read_at_most_ten_pages(page: tuple[Any, PageLog], live_server: LiveServer, sweep: str) -> None:
    """A list that never ends (a page token on every page) is read ten pages deep, then the page
    shows its failed members without their errors instead of asking forever."""
    pg, log = page
    asked: list[str] = []

    def endless(route: Any) -> None:
        asked.append(route.request.url)
        route.fulfill(status=200, content_type="application/json", body='{"runs": [], "next_page_token": "more"}')

    pg.route(re.compile(r".*/v1/runs\?.*"), endless)
    _open(pg, live_server, f"/sweeps/{sweep}")
    rows = pg.locator("#failures-table tbody tr")
    assert rows.count() == 1 and rows.first.locator("td.error").inner_text() == ""
    assert len(asked) == 10, asked
    _clean(log, live_server)


def test_a_finished_sweeps_failures_are_read_again_after_a_failed_page(
    page: tuple[Any, PageLog], live_server: LiveServer, sweep: str
) -> None:
    """On a finished sweep (the page polls it no more), a list of failed runs that cannot be read
    leaves the error empty with a note that says so, and is read again a few seconds later: the
    error then shows and the note goes."""
    pg, log = page
    asked: list[str] = []

    def flaky(route: Any) -> None:
        asked.append(route.request.url)
        if len(asked) == 1:
            problem = '{"type": "about:blank", "title": "Service Unavailable", "status": 503, "detail": "try later"}'
            route.fulfill(status=503, content_type="application/problem+json", body=problem)
        else:
            route.fulfill(response=route.fetch())

    pg.route(re.compile(r".*/v1/runs\?.*"), flaky)
    _open(pg, live_server, f"/sweeps/{sweep}")
    note = pg.locator("#failures-note")
    rows = pg.locator("#failures-table tbody tr")
    assert note.is_visible() and "could not be read" in note.inner_text(), note.inner_text()
    assert "Trying again in 5 s" in note.inner_text(), note.inner_text()
    assert rows.count() == 1 and rows.first.locator("td.error").inner_text() == ""
    pg.wait_for_selector("#failures-table tbody td.error:not(:empty)", timeout=15_000)
    run = live_server.run(rows.first.locator("a").inner_text())
    assert rows.first.locator("td.error").inner_text() == _error_text(run)
    assert not note.is_visible() and len(asked) == 2, asked
    _clean(log, live_server, expected=("503",))


def test_a_finished_sweeps_failures_are_retried_five_times_then_left_to_a_reload(
    clock_page: tuple[Any, PageLog], live_server: LiveServer, sweep: str
) -> None:
    """A list of failed runs that never answers is asked again after 5, 10, 20, 40 and 60 s on the
    page's clock (run ahead by the test), not before, and then no more: the note says to reload."""
    from playwright.sync_api import expect

    pg, log = clock_page
    asked: list[str] = []

    def down(route: Any) -> None:
        asked.append(route.request.url)
        route.fulfill(status=503, content_type="application/problem+json", body='{"title": "Service Unavailable"}')

    pg.route(re.compile(r".*/v1/runs\?.*"), down)
    _open(pg, live_server, f"/sweeps/{sweep}")
    note = pg.locator("#failures-note")
    for n, wait_s in enumerate((5, 10, 20, 40, 60), start=1):
        # Each wait starts once the failed read is handled (the note then names it).
        expect(note).to_contain_text(f"Trying again in {wait_s} s")
        assert len(asked) == n, asked
        pg.clock.run_for(wait_s * 1000 - 1000)
        expect(note).to_contain_text(f"Trying again in {wait_s} s")
        assert len(asked) == n, asked  # not before its time
        pg.clock.run_for(2000)
    expect(note).to_contain_text("Reload the page to try again")
    pg.clock.run_for(600_000)
    expect(note).to_contain_text("Reload the page to try again")
    assert len(asked) == 6 and pg.locator("#failures-table tbody tr").count() == 1
    _clean(log, live_server, expected=("503",))


def test_a_lost_poll_of_a_running_sweep_is_tried_again(
    page: tuple[Any, PageLog], live_server: LiveServer, sweep: str
) -> None:
    """A running sweep's poll that fails leaves the page as it was, says so and polls again: once the
    sweep answers (finished), the note goes and its failed member shows its error."""
    from playwright.sync_api import expect

    pg, log = page
    calls = {"sweep": 0}

    def sweep_doc(route: Any) -> None:  # running, then a 503, then the sweep as it is
        calls["sweep"] += 1
        if calls["sweep"] == 2:
            route.fulfill(status=503, content_type="application/problem+json", body='{"title": "Service Unavailable"}')
            return
        real = route.fetch()
        doc = real.json()
        if calls["sweep"] == 1:
            doc["state"] = "running"
        route.fulfill(response=real, json=doc)

    pg.route(re.compile(rf".*/v1/sweeps/{sweep}$"), sweep_doc)
    _open(pg, live_server, f"/sweeps/{sweep}")
    error = pg.locator("#sweep-error")
    expect(error).to_contain_text("Lost the sweep: Service Unavailable; retrying.", timeout=15_000)
    assert pg.locator("#results").is_visible() and pg.locator("#sweep-facts").inner_text()  # the page is kept
    expect(error).to_be_hidden(timeout=15_000)
    pg.wait_for_selector("#failures-table tbody td.error:not(:empty)", timeout=15_000)
    run = live_server.run(pg.locator("#failures-table tbody tr a").first.inner_text())
    assert pg.locator("#failures-table tbody td.error").first.inner_text() == _error_text(run)
    assert calls["sweep"] == 3, calls
    _clean(log, live_server, expected=("503",))


def test_a_hung_poll_of_a_running_sweep_is_given_up_and_tried_again(
    clock_page: tuple[Any, PageLog], live_server: LiveServer, sweep: str
) -> None:
    """A running sweep's poll that never answers holds the page 30 s on its clock (run ahead by the
    test), not a second less: the page then says it lost the sweep, polls again 4 s later and shows
    the sweep once it answers."""
    from playwright.sync_api import expect

    pg, log = clock_page
    calls = {"sweep": 0}

    def sweep_doc(route: Any) -> None:  # running, then no answer at all, then the sweep as it is
        calls["sweep"] += 1
        if calls["sweep"] == 2:
            return  # the request stays open until the page gives it up
        real = route.fetch()
        doc = real.json()
        if calls["sweep"] == 1:
            doc["state"] = "running"
        route.fulfill(response=real, json=doc)

    def wait_calls(n: int) -> None:
        for _ in range(200):
            if calls["sweep"] >= n:
                return
            pg.wait_for_timeout(25)
        raise AssertionError(f"poll {n} never came: {calls}")

    pg.route(re.compile(rf".*/v1/sweeps/{sweep}$"), sweep_doc)  # the clock stands still: exact margins
    _open(pg, live_server, f"/sweeps/{sweep}")
    error = pg.locator("#sweep-error")
    pg.clock.run_for(2_000)  # the page's poll interval: the poll that hangs
    wait_calls(2)
    pg.clock.run_for(29_000)
    assert not error.is_visible() and calls["sweep"] == 2, calls
    pg.clock.run_for(1_500)
    expect(error).to_contain_text(f"Lost the sweep: No answer from /v1/sweeps/{sweep} within 30 s; retrying.")
    assert calls["sweep"] == 2 and pg.locator("#sweep-facts").inner_text()  # the page is kept
    pg.clock.run_for(4_000)
    wait_calls(3)
    expect(error).to_be_hidden()
    pg.wait_for_selector("#failures-table tbody td.error:not(:empty)", timeout=15_000)
    assert calls["sweep"] == 3, calls
    aborted = [e for e in log.errors if "ERR_ABORTED" in e]
    assert len(aborted) == 1 and f"/v1/sweeps/{sweep}" in aborted[0], log.errors  # the hung poll, given up
    _clean(log, live_server, expected=("ERR_ABORTED",))


def test_sweep_failures_list_only_failed_members_as_they_fail(
    page: tuple[Any, PageLog], live_server: LiveServer, sweep: str
) -> None:
    """While the sweep runs, a running member is not a failure; once it has failed, the next poll
    lists it with its error (read then, since the failed members changed)."""
    pg, log = page
    calls = {"sweep": 0, "csv": 0}

    def sweep_doc(route: Any) -> None:  # the first poll sees the sweep running, then as it is
        calls["sweep"] += 1
        real = route.fetch()
        doc = real.json()
        if calls["sweep"] == 1:
            doc["state"] = "running"
        route.fulfill(response=real, json=doc)

    def members(route: Any) -> None:  # the member that fails is still running at the first poll
        calls["csv"] += 1
        real = route.fetch()
        body = real.text() if calls["csv"] > 1 else real.text().replace(",failed,", ",running,")
        route.fulfill(response=real, body=body)

    pg.route(re.compile(rf".*/v1/sweeps/{sweep}$"), sweep_doc)
    pg.route(re.compile(rf".*/v1/sweeps/{sweep}/runs\.csv$"), members)
    _open(pg, live_server, f"/sweeps/{sweep}")
    assert pg.locator("#failures-table tbody tr").count() == 0 and pg.locator("#failures-empty").is_visible()
    assert not [u for u in log.requests if "/v1/runs?" in u]  # no failed member: no errors to read
    pg.wait_for_selector("#failures-table tbody td.error:not(:empty)", timeout=15_000)
    rows = pg.locator("#failures-table tbody tr")
    run = live_server.run(rows.first.locator("a").inner_text())
    assert rows.count() == 1 and run["state"] == "failed"
    assert rows.first.locator("td.error").inner_text() == _error_text(run)
    assert len([u for u in log.requests if "/v1/runs?" in u]) == 1 and calls["csv"] >= 2, calls
    _clean(log, live_server)


def test_api_docs_render_offline(page: tuple[Any, PageLog], live_server: LiveServer) -> None:
    """The Swagger UI at /v1/docs renders the OpenAPI 3.1 description from the vendored files alone."""
    pg, log = page
    pg.goto(live_server.base_url + "/v1/docs")
    pg.wait_for_selector(".swagger-ui .info .title", timeout=30_000)
    assert pg.inner_text(".swagger-ui .info .title").startswith("spinaxis")
    spec = live_server.client.get("/v1/openapi.json").json()
    operations = sum(len(item) for item in spec["paths"].values())
    pg.wait_for_function(f"document.querySelectorAll('.opblock').length >= {operations}", timeout=30_000)
    assert pg.locator(".opblock-summary-path", has_text="/v1/sweeps/{sweep_id}/runs.csv").count() == 1
    assert any(u.endswith("/dashboard/static/vendor/swagger-ui/swagger-ui-bundle.js") for u in log.requests)
    _clean(log, live_server)


def test_unknown_sweep_says_so(page: tuple[Any, PageLog], live_server: LiveServer) -> None:
    pg, log = page
    _open(pg, live_server, "/sweeps/run_00000000000000000000000000", loaded="unavailable")
    assert "No sweep with id run_00000000000000000000000000" in pg.inner_text("#sweep-unavailable")
    _clean(log, live_server, expected=("status of 404",))


def test_sweep_page_degrades_without_a_sweeps_api(page: tuple[Any, PageLog], bare_server: str) -> None:
    # The dashboard alone on an app without the /v1 routes: the page asks the capabilities, not /v1/sweeps.
    pg, log = page
    pg.goto(bare_server + "/sweeps/run_00000000000000000000000000")
    pg.wait_for_selector("body[data-loaded]", state="attached", timeout=30_000)
    assert pg.get_attribute("body", "data-loaded") == "unavailable"
    notice = pg.locator("#sweep-unavailable")
    assert notice.is_visible() and "Sweeps are not available on this server" in notice.inner_text()
    assert pg.locator("#results").is_hidden()
    assert not [u for u in log.requests if "/v1/sweeps" in u]
    assert log.errors == [], log.errors


@pytest.mark.parametrize("which", ["home", "run", "secular"])
def test_pages_fit_a_narrow_window(page: tuple[Any, PageLog], live_server: LiveServer, runs: Runs, which: str) -> None:
    pg, log = page
    pg.set_viewport_size({"width": 700, "height": 900})
    _open(pg, live_server, {"home": "/", "run": f"/runs/{runs.scan}", "secular": "/analysis/secular"}[which])
    width = pg.evaluate("() => document.documentElement.scrollWidth")
    assert width <= 700, width
    _clean(log, live_server)
