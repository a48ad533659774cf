"""The console page in Debian's Chromium (headless, driven by Playwright): talk to the robot,
see the candidates highlighted, answer its question, watch the mission complete. Screenshots
go to test-artifacts/."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

CHROMIUM = "/usr/bin/chromium"
ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]

pytestmark = pytest.mark.skipif(not Path(CHROMIUM).exists() or shutil.which("chromium") is None,
                                reason="Debian's chromium is not installed (make test installs it when root)")


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")), executable_path=CHROMIUM, headless=True,
            args=ARGS, viewport={"width": 1440, "height": 900})
        yield ctx
        ctx.close()


def _open(browser, served, token: str):
    page = browser.new_page()
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{served.url}/#token={token}")
    page.wait_for_selector("[data-testid=view] img[src^=blob]", timeout=20000)
    return page, errors


def test_talk_answer_and_watch_the_mission(browser, served, token):
    from playwright.sync_api import expect

    page, errors = _open(browser, served, token)
    assert "token" not in page.url  # the token left the address bar at once
    ARTIFACTS.mkdir(exist_ok=True)
    for attempt in range(3):
        if attempt:
            page.click("[data-testid=new-request]")
        page.fill("[data-testid=say]", "Please go to the chair.")
        page.press("[data-testid=say]", "Enter")
        cands = page.locator("[data-testid=candidate]")
        expect(cands.first).to_be_visible(timeout=20000)
        n = cands.count()
        assert n > 1
        # the views showing a candidate stand out, and their images are drawn with them highlighted
        expect(page.locator("[data-testid=views].narrowing")).to_have_count(1)
        highlighted = page.locator("[data-testid=view].has-cand")
        assert highlighted.count() >= 1
        assert cands.first.get_attribute("data-id") in highlighted.first.get_attribute("data-highlight").split(",")
        page.screenshot(path=str(ARTIFACTS / "console-candidates.png"))
        # answer the robot's questions: one of its buttons, or the label it asks for
        target = page.locator("[data-testid=candidate].chip.target")
        for k in range(4):
            if target.count():
                break
            replies = page.locator(".msg.robot").count()
            choices = page.locator("[data-testid=choice]")
            if choices.count():
                choices.nth(min(attempt if k == 0 else 0, choices.count() - 1)).click()
            else:
                cid = cands.nth(min(attempt, cands.count() - 1)).get_attribute("data-id")
                page.fill("[data-testid=say]", f"I mean {cid}.")
                page.press("[data-testid=say]", "Enter")
            expect(page.locator(".msg.robot")).to_have_count(replies + 1, timeout=20000)
        expect(target).to_have_count(1)
        tid = target.get_attribute("data-id")
        row = page.locator("[data-testid=mission]", has_text=tid).first
        expect(row).to_be_visible(timeout=20000)
        expect(row).to_have_attribute("data-status", re.compile("succeeded|failed"), timeout=60000)
        if row.get_attribute("data-status") == "succeeded":
            break
    assert row.get_attribute("data-status") == "succeeded"
    expect(page.locator("[data-testid=robot-status]")).to_contain_text("idle")
    page.screenshot(path=str(ARTIFACTS / "console-mission.png"), full_page=True)
    # a reload shows the same dialogue (kept by the server, named in the tab's session)
    said = page.locator(".msg.user").count()
    page.reload()
    expect(page.locator(".msg.user")).to_have_count(said, timeout=20000)
    expect(page.locator("[data-testid=candidate].chip.target")).to_have_attribute("data-id", tid)
    assert not errors, errors


def test_narrow_screen_and_sweep_progress(browser, served, token):
    from playwright.sync_api import expect

    page, errors = _open(browser, served, token)
    page.set_viewport_size({"width": 420, "height": 900})
    page.screenshot(path=str(ARTIFACTS / "console-narrow.png"), full_page=True)
    box = page.locator("[data-testid=say]").bounding_box()
    assert box["width"] < 420 and box["x"] >= 0  # the chat fits the phone's width
    page.set_viewport_size({"width": 1440, "height": 900})
    page.click("[data-testid=sweep]")
    expect(page.locator("#job")).to_be_visible(timeout=5000)
    expect(page.locator("#job-text")).to_contain_text("sweep", timeout=5000)
    expect(page.locator("[data-testid=view]")).to_have_count(16, timeout=60000)  # p1 and the new sweep
    assert not errors, errors
