"""The vlm and hybrid resolvers against a real Chat Completions server on 127.0.0.1."""

import base64
import io
import json
import time

import pytest
from PIL import Image

from ambinav.dialogue.base import DialogueContext, Resolution, make_resolver
from ambinav.vlm.resolver import HybridResolver, VLMResolver

MISSION = json.dumps({"action": "go_to", "category": "chair", "time": None, "time_text": None,
                      "position": None, "destination": None, "quantity": 1})


def image_parts(req):
    return [p for m in req["json"]["messages"] if isinstance(m["content"], list)
            for p in m["content"] if p["type"] == "image_url"]


def decoded(part):
    url = part["image_url"]["url"]
    head, body = url.split(",", 1)
    im = Image.open(io.BytesIO(base64.b64decode(body)))
    return head, im.format, im.size


def ctx_after(room, *pairs):
    omap, _ = room
    ctx = DialogueContext(omap, None)
    for text, res in pairs:
        ctx.turns.append(text)
        ctx.resolutions.append(res)
        if res.mission is not None:
            ctx.mission = res.mission
    return ctx


def make(chat, room, strategy="multi", kit=None, **kw):
    script, model = chat
    return VLMResolver(model, strategy=strategy, sweeps=[room[1]], **{**kit.FAST, **kw})


def test_multi_sends_all_views_and_parses_the_paper_format(chat, room, kit):
    script, model = chat
    script.add(MISSION, "The chair is labeled as chair1 in the first image. "
                        "The chair is labeled as chair4 in the sixth image.")
    r = make(chat, room, kit=kit).resolve("Please go to the chair.", DialogueContext(room[0], None))
    assert not r.failed, r.error
    assert r.candidates == ["chair1", "chair4"] and r.question and len(r.choices) == 2
    assert r.mission.category == "chair"
    mission_req, turn_req = script.requests
    # D1 mission parse: structured outputs with our schema, no images
    fmt = mission_req["json"]["response_format"]
    assert fmt["type"] == "json_schema" and fmt["json_schema"]["name"] == "mission"
    assert set(fmt["json_schema"]["schema"]["required"]) >= {"action", "category", "time", "position"}
    assert image_parts(mission_req) == []
    # the VLM turn: 8 JPEG views of 320 x 240 at high detail, set-up instruction first
    parts = image_parts(turn_req)
    assert len(parts) == 8
    for p in parts:
        head, fmt_, size = decoded(p)
        assert head == "data:image/jpeg;base64" and fmt_ == "JPEG" and size == (320, 240)
        assert p["image_url"]["detail"] == "high"
    msgs = turn_req["json"]["messages"]
    assert msgs[0]["role"] == "system" and "labeled as <ID>" in msgs[0]["content"]
    assert turn_req["json"]["model"] == "test-vlm"
    h = {k.lower(): v for k, v in turn_req["headers"].items()}
    assert h["authorization"] == "Bearer sk-test-123456" and h["content-type"].startswith("application/json")
    # token accounting: 2 requests, 8 images of one 512-px tile each (85 + 170)
    assert r.usage["requests"] == 2 and r.usage["images"] == 8 and r.usage["image_tokens"] == 8 * 255
    assert r.usage["text_tokens"] > 0 and r.usage["prompt_tokens"] == 200 and r.usage["prompt"] == "setup-v1"
    assert [q["images"] for q in r.usage["per_request"]] == [0, 8]


def test_later_turns_resend_the_history_with_the_images(chat, room, kit):
    script, _ = chat
    first = Resolution(["chair1", "chair4"], "…", mission=None)
    ctx = ctx_after(room, ("Please go to the chair.", first))
    ctx.mission = __import__("ambinav.dialogue.base", fromlist=["MissionSpec"]).MissionSpec(category="chair")
    script.add("The chair is labeled as chair4 in the sixth image.")
    r = make(chat, room, kit=kit).resolve("The one behind you.", ctx)
    assert r.candidates == ["chair4"] and r.question is None
    msgs = script.requests[0]["json"]["messages"]
    assert [m["role"] for m in msgs] == ["system", "user", "assistant", "user"]
    assert len(image_parts(script.requests[0])) == 8  # stateless API: the views ride along again
    assert "chair1" in msgs[2]["content"] and "chair4" in msgs[2]["content"]
    assert msgs[3]["content"].endswith('"The one behind you."')


@pytest.mark.parametrize("strategy, size", [("grid", None), ("strip", None)])
def test_grid_and_strip_send_one_composed_image(chat, room, kit, strategy, size):
    script, _ = chat
    script.add(MISSION, "The chair is labeled as chair3 in the third image.")
    r = make(chat, room, strategy, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.candidates == ["chair3"], r.error
    parts = image_parts(script.requests[1])
    assert len(parts) == 1
    _, _, (w, h) = decoded(parts[0])
    assert (w >= 8 * 320 and h >= 240) if strategy == "strip" else (w >= 3 * 320 and h >= 3 * 240)
    assert "panel" in script.requests[1]["json"]["messages"][0]["content"]


def test_sequential_sends_one_view_per_round_then_asks(chat, room, kit):
    script, _ = chat
    script.add(MISSION, *["OK"] * 8, "The chair is labeled as chair2 in the first image.")
    r = make(chat, room, "sequential", kit=kit).resolve("Go to the red chair.", DialogueContext(room[0], None))
    assert r.candidates == ["chair2"], r.error
    assert len(script.requests) == 10
    assert [len(image_parts(q)) for q in script.requests[1:]] == list(range(1, 9)) + [8]
    assert r.usage["requests"] == 10


def test_focused_sends_crops_of_the_candidates_only(chat, room, kit):
    script, _ = chat
    ctx = ctx_after(room, ("Go to the chair.", Resolution(["chair1", "chair2", "chair4"], "…")))
    from ambinav.dialogue.base import MissionSpec
    ctx.mission = MissionSpec(category="chair")
    script.add("The chair is labeled as chair2 in the first image.")
    res = make(chat, room, "focused", kit=kit)
    r = res.resolve("The red one.", ctx)
    assert r.candidates == ["chair2"], r.error
    parts = image_parts(script.requests[0])
    shown = res.last_shown
    assert len(parts) == 2 == len(shown.images)
    for p, img, detail in zip(parts, shown.images, shown.details, strict=True):
        assert decoded(p)[2] == (img.shape[1], img.shape[0]) and p["image_url"]["detail"] == detail
    assert r.usage["image_tokens"] == 2 * 85
    last = script.requests[0]["json"]["messages"][-1]
    assert "chair1, chair2, chair4" in last["content"][-1]["text"]
    # earlier turns lose their images; only the current turn carries crops
    assert all(isinstance(m["content"], str) for m in script.requests[0]["json"]["messages"][:-1])


def test_structured_outputs_fall_back_to_text(chat, room, kit):
    script, _ = chat
    script.add(kit.error(400, "response_format json_schema is not supported"),
               "Here you go: " + MISSION, "The chair is labeled as chair1 in the first image.")
    res = make(chat, room, kit=kit)
    r = res.resolve("Take me to a chair.", DialogueContext(room[0], None))
    assert not r.failed and r.mission.category == "chair"
    assert "response_format" in script.requests[0]["json"] and "response_format" not in script.requests[1]["json"]
    assert res.client.structured is False


def test_mission_falls_back_to_local_parsing_on_garbled_json(chat, room, kit):
    script, _ = chat
    script.add('{"action": "go_to", "categ', "The chair is labeled as chair3 in the third image.")
    r = make(chat, room, kit=kit).resolve("Go to the chair by the wall.", DialogueContext(room[0], None))
    assert not r.failed and r.candidates == ["chair3"]
    assert r.mission is not None and "mission_fallback" in r.usage


# --- bad answers: rejected, re-asked once with the error stated, then the turn fails -------------
BAD_REPLIES = [
    "",
    None,
    "I believe it's the one near the window.",
    "The chair is labeled as chair99 in the first image.",
    "The chair is labeled as chair3 in the first image.",
    "The chair is labeled as chair1 in the twelfth image.",
    "The chair is labeled as chair1 or chair2 in the first image.",
    '{"objects": [{"id": "chair1", "image": 1}',
    '{"objects": [{"id": "chair1", "image"',
    '{"objects": [{"image": 2}]}',
    "I'm sorry, I can't help with that.",
    "The chair is labeled as <ID> in the first image.",
    "The table is labeled as table7 in the first image.",
    '{"id": "chair1", "image": 40}',
    "Chair 1.",
]


@pytest.mark.parametrize("bad", BAD_REPLIES)
def test_bad_answer_then_good_answer(chat, room, kit, bad):
    script, _ = chat
    script.add(MISSION, bad, "The chair is labeled as chair1 in the first image.")
    r = make(chat, room, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert not r.failed and r.candidates == ["chair1"]
    retry = script.requests[2]["json"]["messages"]
    assert retry[-1]["role"] == "user" and "cannot be used" in retry[-1]["content"]
    assert len(r.usage["rejected"]) == 1


@pytest.mark.parametrize("bad", BAD_REPLIES)
def test_two_bad_answers_fail_the_turn_but_not_the_dialogue(chat, room, kit, bad):
    script, _ = chat
    script.add(MISSION, bad, bad)
    res = make(chat, room, kit=kit)
    ctx = DialogueContext(room[0], None)
    r = res.resolve("Go to the chair.", ctx)
    assert r.failed and r.error and "rejected twice" in r.error
    assert set(r.candidates) <= set(room[0].by_id)  # never a non-existent object
    ctx.turns.append("Go to the chair.")
    ctx.resolutions.append(r)
    ctx.mission = r.mission
    script.add("The chair is labeled as chair4 in the sixth image.")
    r2 = res.resolve("The one behind you.", ctx)
    assert not r2.failed and r2.candidates == ["chair4"]


def test_two_ids_where_one_was_asked(chat, room, kit):
    script, _ = chat
    asked = Resolution(["chair1", "chair2"], "…", question="Which chair do you mean: chair1 or chair2?",
                       choices=[{"id": "chair1", "label": "chair1"}, {"id": "chair2", "label": "chair2"}])
    ctx = ctx_after(room, ("Go to the chair.", asked))
    from ambinav.dialogue.base import MissionSpec
    ctx.mission = MissionSpec(category="chair")
    two = "The chair is labeled as chair1 in the first image. The chair is labeled as chair2 in the first image."
    script.add(two, "The chair is labeled as chair2 in the first image.")
    r = make(chat, room, kit=kit).resolve("chair2 please.", ctx)
    assert r.candidates == ["chair2"]
    assert "exactly one" in script.requests[1]["json"]["messages"][-1]["content"]


# --- transport failures -------------------------------------------------------------------------
def test_http_500_is_retried(chat, room, kit):
    script, _ = chat
    script.add(MISSION, kit.error(500), kit.error(503), "The chair is labeled as chair1 in the first image.")
    r = make(chat, room, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.candidates == ["chair1"] and len(script.requests) == 4


def test_http_500_until_retries_run_out(chat, room, kit):
    script, _ = chat
    script.add(MISSION, kit.error(500), kit.error(500), kit.error(500), kit.error(500))
    r = make(chat, room, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.failed and "HTTP 500" in r.error and "3 attempts" in r.error


def test_429_honours_retry_after(chat, room, kit):
    script, _ = chat
    script.add(MISSION, kit.error(429, "slow down", {"Retry-After": "1"}),
               "The chair is labeled as chair1 in the first image.")
    r = make(chat, room, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.candidates == ["chair1"]
    assert script.requests[2]["t"] - script.requests[1]["t"] >= 0.95


def test_429_asking_to_wait_past_the_deadline_fails_at_once(chat, room, kit):
    script, _ = chat
    script.add(MISSION, kit.error(429, "slow down", {"Retry-After": "30"}))
    t0 = time.monotonic()
    r = make(chat, room, kit=kit, turn_deadline=3).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.failed and "429" in r.error and "deadline" in r.error and time.monotonic() - t0 < 2


def test_a_hang_past_the_deadline_ends_the_turn_in_time(chat, room, kit):
    script, _ = chat
    script.add(MISSION, kit.Hang(2.5))
    t0 = time.monotonic()
    r = make(chat, room, kit=kit, timeout=5, turn_deadline=1.0).resolve(
        "Go to the chair.", DialogueContext(room[0], None))
    assert r.failed and ("deadline" in r.error or "timed out" in r.error)
    assert time.monotonic() - t0 < 1.8


@pytest.mark.parametrize("body", [b"<html>bad gateway</html>", b'{"choices": []}', b'{"choices": [{"messa'])
def test_unreadable_bodies_are_retried_then_fail(chat, room, kit, body):
    script, _ = chat
    script.add(MISSION, body, body, body)
    r = make(chat, room, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.failed and r.error


def test_refusal_field_and_truncation(chat, room, kit):
    script, _ = chat
    script.add(MISSION, kit.completion(None, refusal="I can't help with that."),
               kit.completion("The chair is labeled as chair1 in the fi", finish_reason="length"))
    r = make(chat, room, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.failed and "cut off" in r.error
    assert "declined" in script.requests[2]["json"]["messages"][-1]["content"]


def test_the_key_never_leaks(chat, room, kit):
    script, _ = chat
    script.add(kit.error(401, "Incorrect API key provided: sk-test-123456."))
    r = make(chat, room, kit=kit).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.failed and "401" in r.error
    assert "sk-test-123456" not in json.dumps(r.to_dict())


def test_no_views_is_a_failed_turn_not_a_crash(chat, room, kit):
    script, model = chat
    r = VLMResolver(model, **kit.FAST).resolve("Go to the chair.", DialogueContext(room[0], None))
    assert r.failed and "sweeps" in r.error and script.requests == []


@pytest.mark.parametrize("make", [lambda tmp: tmp / "nowhere", lambda tmp: tmp,
                                  lambda tmp: [tmp / "nowhere"]])
def test_a_wrong_sweeps_path_fails_at_once(chat, room, kit, tmp_path, make):
    from ambinav.errors import NotFoundError

    script, model = chat
    with pytest.raises(NotFoundError, match="neither a sweep directory nor a folder of them"):
        VLMResolver(model, sweeps=make(tmp_path), **kit.FAST)
    with pytest.raises(NotFoundError):
        make_resolver(f"hybrid:{model}", sweeps=make(tmp_path))
    assert script.requests == []
    assert VLMResolver(model, sweeps=[room[1]], **kit.FAST)._sweep_arg == [room[1]]


def test_a_wrong_sweeps_variable_fails_at_once(chat, kit, tmp_path, monkeypatch):
    from ambinav.errors import NotFoundError

    _, model = chat
    monkeypatch.setenv("AMBINAV_VLM_SWEEPS", str(tmp_path / "nowhere"))
    with pytest.raises(NotFoundError, match="nowhere: neither a sweep directory"):
        VLMResolver(model, **kit.FAST)


def test_registered_by_name(chat, room, kit):
    _, model = chat
    assert isinstance(make_resolver(f"vlm:{model}", sweeps=[room[1]]), VLMResolver)


# --- hybrid -----------------------------------------------------------------------------------
class ColourFilter:
    """A stand-in narrowing resolver for the hybrid tests: keeps the candidates of the said colour."""

    name = "colour"

    def resolve(self, text, ctx):
        pool = ctx.candidates or [o.id for o in ctx.omap.objects if o.category == "chair"]
        by = ctx.omap.by_id
        keep = [c for c in pool if by[c].color in text.lower()] or pool
        return Resolution(sorted(keep), f"{len(keep)} left")


def test_hybrid_map_narrows_vlm_decides(chat, room, kit):
    script, model = chat
    script.add("The chair is labeled as chair4 in the second image.")
    h = HybridResolver(model, map_resolver=ColourFilter(), sweeps=[room[1]], **kit.FAST)
    r = h.resolve("The black chair behind you.", DialogueContext(room[0], None))
    assert r.candidates == ["chair4"] and r.usage["decided_by"] == "vlm"
    assert len(image_parts(script.requests[0])) == 2  # focused: chair1 (view 0) and chair4 (view 5)
    assert "chair1, chair4" in script.requests[0]["json"]["messages"][-1]["content"][-1]["text"]


def test_hybrid_disagreement_keeps_the_map(chat, room, kit):
    script, model = chat
    outside = "The chair is labeled as chair2 in the first image."
    script.add(outside, outside)
    h = HybridResolver(model, map_resolver=ColourFilter(), strategy="multi", sweeps=[room[1]], **kit.FAST)
    r = h.resolve("The black chair.", DialogueContext(room[0], None))
    assert not r.failed and r.candidates == ["chair1", "chair4"] and r.usage["decided_by"] == "map"
    assert "still in question" in script.requests[1]["json"]["messages"][-1]["content"]


def test_hybrid_skips_the_vlm_when_the_map_is_sure(chat, room, kit):
    script, model = chat
    h = HybridResolver(model, map_resolver=ColourFilter(), sweeps=[room[1]], **kit.FAST)
    r = h.resolve("The red chair.", DialogueContext(room[0], None))
    assert r.candidates == ["chair2"] and script.requests == []


def test_hybrid_with_the_map_resolver_in_a_session(chat, room, kit):
    from ambinav.dialogue.session import DialogueSession

    script, model = chat
    script.add(" ".join(f"The chair is labeled as {c} in the {w} image." for c, w in
                        [("chair1", "first"), ("chair2", "first"), ("chair3", "second"), ("chair4", "third")]),
               "The chair is labeled as chair4 in the second image.")
    s = DialogueSession(room[0], resolver=HybridResolver(model, sweeps=[room[1]], **kit.FAST))
    r1 = s.turn("Please go to the chair.")
    assert r1.candidates == ["chair1", "chair2", "chair3", "chair4"] and r1.usage["decided_by"] == "vlm"
    r2 = s.turn("The black one.")
    assert r2.candidates == ["chair4"] and s.target == "chair4"
    assert len(script.requests) == 2  # the map parsed the mission: no LLM request
    assert [len(image_parts(q)) for q in script.requests] == [3, 2]
    assert "Only these objects can be meant: chair1, chair4." in \
        script.requests[1]["json"]["messages"][-1]["content"][-1]["text"]


def test_png_parts_and_a_vllm_model_string(chat, room, kit):
    script, model = chat
    base = model.split("#")[0]
    script.add(MISSION, "The chair is labeled as chair3 in the third image.")
    res = VLMResolver(f"vllm:{base}#Qwen/Qwen2.5-VL-7B-Instruct", strategy="multi", detail="low",
                      image_format="png", sweeps=[room[1]], **kit.FAST)
    r = res.resolve("Go to the blue chair.", DialogueContext(room[0], None))
    assert r.candidates == ["chair3"]
    req = script.requests[1]["json"]
    assert req["model"] == "Qwen/Qwen2.5-VL-7B-Instruct"
    parts = image_parts(script.requests[1])
    assert len(parts) == 8 and all(decoded(p)[:3] == ("data:image/png;base64", "PNG", (320, 240)) for p in parts)
    assert all(p["image_url"]["detail"] == "low" for p in parts) and r.usage["image_tokens"] == 8 * 85


def test_an_imported_map_shows_its_colour_images(chat, kit, tmp_path):
    """Published data (bench import-visdia) has images and boxes but no sweep directories."""
    import cv2
    import numpy as np

    from ambinav.mapping.objectmap import ObjectMap

    script, model = chat
    for i in range(8):
        cv2.imwrite(str(tmp_path / f"color_image_{i}.jpg"), np.full((120, 160, 3), 25 * i, np.uint8))
    (tmp_path / "objects.json").write_text(json.dumps({
        "images": [f"color_image_{i}.jpg" for i in range(8)], "snapshot_points": [{"id": "p1", "pose": [0, 0, 0]}],
        "objects": [{"id": f"chair{k}", "category": "chair", "center": [1, k],
                     "views": [{"sweep": "p1", "view": k, "bbox": [10, 10, 60, 90]}]} for k in (1, 2)]}))
    omap = ObjectMap.load(tmp_path / "objects.json")
    script.add(MISSION, "The chair is labeled as chair2 in the third image.")
    r = VLMResolver(model, **kit.FAST).resolve("Please go to the chair.", DialogueContext(omap, None))
    assert not r.failed, r.error
    assert r.candidates == ["chair2"]
    parts = image_parts(script.requests[-1])
    assert len(parts) == 8 and decoded(parts[0])[2] == (160, 120)
