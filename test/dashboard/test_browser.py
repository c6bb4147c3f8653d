"""The dashboard page in headless Chromium: live over DDS, from a recording, with a token."""

from __future__ import annotations

import http.client
import json
import os
import shutil
import signal
import ssl
import subprocess
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import pytest

from test.conftest import PARAMS_FILE, write_params
from test.dashboard.conftest import DashboardProcess
from test.live.synthetic import Episode, sensor_messages, write_bag
from test.ros.conftest import RosSession, wait_for
from test.ros.test_node_dds import Collector, Feeder, topic_types
from test.ros.test_node_process import node_process
from wr_force_monitor.config.params import MonitorParams, load_params
from wr_force_monitor.core.safety import ERROR
from wr_force_monitor.dashboard.recording import RecordingIndex
from wr_force_monitor.offline.replay import replay_file

#: Where the screenshot of the live page with a raised alarm goes (also kept in tmp_path).
SCREENSHOT_ENV = "WR_FORCE_MONITOR_DASHBOARD_SCREENSHOT"


def card_text(browser: Any, wheelset: str) -> str:
    """The text of a wheelset's card (read in one script: the page redraws it every frame)."""
    got = browser.execute_script(
        "const c = document.querySelector(`.card[data-wheelset='${arguments[0]}']`);"
        "return c ? c.innerText : '';",
        wheelset,
    )
    return str(got)


def text_of(browser: Any, element_id: str) -> str:
    return str(
        browser.execute_script(
            "return document.getElementById(arguments[0]).innerText;", element_id
        )
    )


def card_level(browser: Any, wheelset: str) -> str | None:
    got = browser.execute_script(
        "const c = document.querySelector(`.card[data-wheelset='${arguments[0]}']`);"
        "return c ? c.dataset.level : null;",
        wheelset,
    )
    return got if isinstance(got, str) else None


def shown(browser: Any, wheelset: str, field: str) -> str:
    return str(
        browser.execute_script(
            "const e = document.querySelector("
            "`.card[data-wheelset='${arguments[0]}'] [data-field='${arguments[1]}']`);"
            "return e ? e.textContent : null;",
            wheelset,
            field,
        )
    )


def levels_drawn(browser: Any, wheelset: str) -> list[dict[str, Any]]:
    log = browser.execute_script("return window.dashboard.levelLog;")
    return [e for e in log if e["wheelset"] == wheelset]


def wait_page(browser: Any, condition: Any, timeout_s: float, what: str) -> None:
    def page() -> str:
        state = browser.execute_script(
            "const a = window.dashboard; return JSON.stringify({conn: "
            "document.getElementById('conn').innerText, log: a && a.levelLog.slice(-8), "
            "frame: a && a.frame && a.frame.monitors.map(m => [m.name, m.warning, "
            "m.wheelsets.map(w => [w.id, w.level, w.dashboard_stale])])});"
        )
        return f"{what}; the page: {state}"

    wait_for(lambda: bool(condition()), timeout_s, page)


def last_values(collector: Collector, wheelset: str) -> dict[str, float]:
    m = collector.safety[wheelset][-1]
    return dict(zip(m.name, m.position, strict=True))


@pytest.mark.dds
@pytest.mark.slow
def test_live_page_shows_a_raised_and_cleared_alarm_and_reconnects_after_a_node_restart(
    ros: RosSession,
    tmp_path: Path,
    params: MonitorParams,
    dashboard_factory: Any,
    browser: Any,
) -> None:
    pfile = write_params(tmp_path / "p.yaml")
    node = node_process(pfile, ros.domain_id, "--ros-args", "-p", "alarm_period_s:=0.5")
    try:
        dash: DashboardProcess = dashboard_factory(domain=ros.domain_id)
        messages = sensor_messages(params, 400, episode=Episode("ws1", 2.0, 2.5), seed=3)
        out = Collector(ros, [w.id for w in params.vehicle.wheelsets])
        feeder = Feeder(ros, topic_types(messages))
        ros.start()
        feeder.wait_connected(60.0)
        out.wait_connected(60.0)
        browser.get(dash.url)
        wait_page(browser, lambda: card_level(browser, "ws6") == "STALE", 30.0, "ws6 STALE")
        assert "STALE: no complete input sample" in card_text(browser, "ws1")
        wait_page(
            browser,
            lambda: (
                browser.execute_script(
                    "const e = document.querySelector('[data-publishers]');"
                    "return e && e.dataset.publishers;"
                )
                == "1"
            ),
            20.0,
            "1 publisher of the alarms",
        )

        publisher = threading.Thread(target=feeder.publish, args=(messages,))
        publisher.start()
        try:
            wait_page(browser, lambda: card_level(browser, "ws1") == "ERROR", 60.0, "ws1 ERROR")
            shot = tmp_path / "dashboard.png"
            browser.save_screenshot(str(shot))
            if os.environ.get(SCREENSHOT_ENV):
                shutil.copy(shot, os.environ[SCREENSHOT_ENV])
        finally:
            publisher.join()
        n = len([1 for _, t, _ in messages if t == "/ws6/primary/deflection"])
        wait_for(lambda: len(out.safety["ws1"]) >= n - 2, 30.0, "the node's last samples")
        # the alarm as the page drew it: raised with the node's own sentence, then cleared
        wait_page(
            browser,
            lambda: [e["level"] for e in levels_drawn(browser, "ws1")][-1:] == ["OK"],
            20.0,
            "ws1 drawn OK again",
        )
        drawn = levels_drawn(browser, "ws1")
        errors = [e for e in drawn if e["level"] == "ERROR"]
        assert errors, drawn
        sent = {st.message for a in out.alarms for st in a.status if st.level[0] == ERROR}
        # the node's own sentence (flange climb, then the track-shift force: which ones the
        # page drew depends on how fast it could redraw, always the latest)
        assert errors[0]["message"] in sent, (errors, sent)
        assert all(e["message"] in sent for e in errors)
        # numbers: the last safety vector the node published, as the page shows it (the
        # page and the collector are two subscribers: wait until both hold the last one)
        fields = ("yq_mean_L", "yq_mean_R", "yq_L", "dq_q_mean_R")

        def page_agrees() -> bool:
            last = last_values(out, "ws1")
            want = [f"{last[f]:.2f}" for f in fields] + [f"{abs(last['H_mean']) / 1000:.1f}"]
            got = [shown(browser, "ws1", f) for f in fields] + [shown(browser, "ws1", "H_mean_kN")]
            return got == want

        wait_page(
            browser,
            page_agrees,
            20.0,
            "the page showing the node's last safety vector",
        )
        v = last_values(out, "ws1")
        for f in fields:
            assert shown(browser, "ws1", f) == f"{v[f]:.2f}", f
        assert shown(browser, "ws1", "H_mean_kN") == f"{abs(v['H_mean']) / 1000:.1f}"
        schematic_q = browser.execute_script(
            "return document.querySelector('svg.tram').textContent;"
        )
        assert f"Q {v['Q_L'] / 1000:.1f} kN" in schematic_q

        # the node stops: its wheelsets turn STALE on the page, "no publisher" warned
        node.send_signal(signal.SIGTERM)
        node.wait(timeout=30)
        wait_page(
            browser,
            lambda: "no message from the node" in card_text(browser, "ws1"),
            20.0,
            "ws1 STALE (dashboard)",
        )
        wait_page(
            browser,
            lambda: "is the node running" in text_of(browser, "warnings"),
            20.0,
            "the no-publisher warning",
        )
        # ... and back when it restarts: same page, no reload
        node = node_process(pfile, ros.domain_id, "--ros-args", "-p", "alarm_period_s:=0.5")
        feeder.wait_connected(60.0)
        before = len(out.safety["ws1"])
        again = sensor_messages(params, 150, seed=4)
        feeder.publish(again)
        wait_for(lambda: len(out.safety["ws1"]) >= before + 100, 30.0, "the restarted node")
        wait_page(
            browser,
            lambda: (
                card_level(browser, "ws1") == "OK"
                and "no message from the node" not in card_text(browser, "ws1")
            ),
            20.0,
            "ws1 live and OK after the restart",
        )
        assert text_of(browser, "conn") == "live"
        assert "is the node running" not in text_of(browser, "warnings")
    finally:
        if node.poll() is None:
            node.send_signal(signal.SIGTERM)
            node.wait(timeout=30)


def _replayed(folder: Path) -> Path:
    params = load_params(PARAMS_FILE)
    msgs = sensor_messages(params, 300, episode=Episode("ws2", 1.0, 1.5), seed=5)
    bag = write_bag(folder / "in.mcap", msgs)
    out = folder / "recordings" / "ws2_flange_climb.mcap"
    out.parent.mkdir()
    replay_file(bag, params, out)
    return out


@pytest.mark.slow
def test_a_recording_scrubbed_to_its_alarm_shows_it_as_it_was(
    tmp_path: Path, dashboard_factory: Any, browser: Any
) -> None:
    rec = _replayed(tmp_path)
    index = RecordingIndex(rec, step_s=1.0 / 15.0)
    dash = dashboard_factory("--no-live", "--recordings", str(rec.parent))
    browser.get(dash.url)
    wait_page(
        browser,
        lambda: browser.find_elements("css selector", "#changes button[data-level='ERROR']"),
        30.0,
        "the alarm changes of the recording",
    )
    raised = next(
        c for c in index.alarm_changes() if c["wheelset"] == "ws2" and c["level"] == "ERROR"
    )
    browser.find_element("css selector", "#changes button[data-level='ERROR']").click()
    wait_page(browser, lambda: card_level(browser, "ws2") == "ERROR", 20.0, "ws2 ERROR")
    assert raised["message"] in card_text(browser, "ws2")
    want = index.frame_at(raised["t_ns"])
    ws2 = next(w for w in want["monitors"][0]["wheelsets"] if w["id"] == "ws2")
    assert shown(browser, "ws2", "yq_L") == f"{ws2['values']['yq_L']:.2f}"
    assert browser.execute_script(
        "return document.querySelector(\"[data-wheel='ws2-left'],[data-wheel='ws2-right']\")"
        " && [...document.querySelectorAll(\"[data-wheel^='ws2-']\")].map(e => e.dataset.level);"
    ) == [ws2["wheels"]["left"], ws2["wheels"]["right"]]
    # scrub to the end: cleared
    browser.execute_script(
        "const s = document.getElementById('scrub'); s.value = s.max;"
        "s.dispatchEvent(new Event('input'));"
    )
    wait_page(browser, lambda: card_level(browser, "ws2") == "OK", 20.0, "ws2 OK at the end")


def _get(
    url: str, headers: dict[str, str] | None = None, method: str = "GET", ctx: Any = None
) -> tuple[int, str]:
    req = urllib.request.Request(url, headers=headers or {}, method=method)
    try:
        with urllib.request.urlopen(req, timeout=20, context=ctx) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read().decode()


def test_a_token_is_required_when_set_and_the_dashboard_is_read_only(
    tmp_path: Path, dashboard_factory: Any, browser: Any
) -> None:
    token = "s3cret-token-for-the-test-0123"
    (tmp_path / "token").write_text(token + "\n")
    rec = tmp_path / "recordings"
    rec.mkdir()
    dash = dashboard_factory(
        "--no-live", "--recordings", str(rec), "--token-file", str(tmp_path / "token")
    )
    assert dash.url.endswith(f"/?token={token}")
    status, body = _get(dash.base + "/api/info")
    assert status == 401 and "requires its token" in body
    assert _get(dash.base + "/api/info?token=wrong-token-0123456789")[0] == 401
    status, body = _get(dash.base + "/api/info", {"Authorization": f"Bearer {token}"})
    assert status == 200 and json.loads(body)["security"]["token_required"] is True
    for method in ("POST", "PUT", "DELETE"):
        status, body = _get(dash.base + "/api/info", {"Authorization": f"Bearer {token}"}, method)
        assert status == 405 and "read-only" in body
    # the browser without the token is refused; with it, the page works and keeps a cookie
    browser.get(dash.base + "/")
    assert "requires its token" in browser.find_element("tag name", "body").text
    browser.get(dash.url)
    wait_page(
        browser,
        lambda: "token" in text_of(browser, "security"),
        20.0,
        "the page's security line",
    )
    assert "read-only" in text_of(browser, "security")
    cookies = {c["name"]: c for c in browser.get_cookies()}
    assert cookies["wrfm_dashboard_token"]["httpOnly"] is True


def test_tls_with_a_certificate_and_key(tmp_path: Path, dashboard_factory: Any) -> None:
    if shutil.which("openssl") is None:
        pytest.fail("this test makes its certificate with openssl")
    cert, key = tmp_path / "cert.pem", tmp_path / "key.pem"
    subprocess.run(
        [
            "openssl",
            "req",
            "-x509",
            "-newkey",
            "rsa:2048",
            "-nodes",
            "-subj",
            "/CN=localhost",
            "-days",
            "1",
            "-keyout",
            str(key),
            "-out",
            str(cert),
        ],
        check=True,
        capture_output=True,
    )
    rec = tmp_path / "r"
    rec.mkdir()
    dash = dashboard_factory(
        "--no-live",
        "--recordings",
        str(rec),
        "--tls-cert",
        str(cert),
        "--tls-key",
        str(key),
        env={"WR_FORCE_MONITOR_DASHBOARD_TOKEN": "a-token-of-twenty-chars"},
    )
    assert dash.url.startswith("https://127.0.0.1:")
    ctx = ssl.create_default_context(cafile=str(cert))
    ctx.check_hostname = False
    status, body = _get(dash.base + "/api/info?token=a-token-of-twenty-chars", ctx=ctx)
    assert status == 200 and json.loads(body)["security"]["tls"] is True
    with pytest.raises((urllib.error.URLError, ConnectionError, http.client.HTTPException)):
        urllib.request.urlopen(dash.base.replace("https", "http") + "/api/info", timeout=10)


def test_bad_options_are_refused_by_name(dashboard_factory: Any, tmp_path: Path) -> None:
    import sys

    from test.conftest import ROOT

    cmd = [sys.executable, "-m", "wr_force_monitor.cli.main", "dashboard", "--port", "0"]
    child = subprocess.run(
        [*cmd, "--namespace", "/tram 7", "--no-live", "--tls-cert", str(tmp_path / "c.pem")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
        env=dict(os.environ),
    )
    assert child.returncode == 2 and "Traceback" not in child.stderr
    assert "--namespace: namespace '/tram 7' is not a ROS namespace" in child.stderr
    assert "--no-live needs at least one --recordings PATH" in child.stderr
    time.sleep(0)  # nothing left running: the command refused before listening
