#!/usr/bin/env python3
"""Independent check of a ridecontrol MCAP log with Foxglove's Python `mcap` reader and the
`jsonschema` validator (the checks of shared/reference/mcap.md section 6).

Usage: check_mcap.py LOG.mcap [--expect-status ok|failed|interrupted|any] [--validate-every N]

Checks: the file opens with CRC validation and ends with the magic; header profile "" and a
ridecontrol library string; summary with statistics, chunk and metadata indexes; every channel
has a jsonschema schema (foxglove.* / catamaran.* names) that obeys the viewer rules and
every message validates against it; no null / NaN / Infinity; log_time == publish_time,
strictly increasing per channel, equal to the `timestamp` and `t_s` fields; per-step topics
have one message per logged step with sequence = step index; unit quaternions (1e-9); frame
tree world -> hull -> actuators; scene entities on known frames; `scenario` and `summary`
metadata. Exit code 0 when every check passes, 1 otherwise.
"""

import argparse
import json
import math
import sys
from collections import defaultdict

import jsonschema
from mcap.reader import make_reader

MAGIC = b"\x89MCAP0\r\n"
SCENARIO_KEYS = [
    "scenario", "scenario_sha256", "seed", "dt_s", "duration_s", "speed_kn", "sea",
    "controller", "crate_version", "git_commit",
]
PER_STEP_PREFIXES = ("/sim/", "/tf/")
# Topics under those prefixes that are not per step: the record of live parameter changes
# (`run --live`: one message at t = 0 and one per change).
EVENT_TOPICS = ("/sim/parameters",)


def per_step(topic):
    return topic.startswith(PER_STEP_PREFIXES) and topic not in EVENT_TOPICS


class Checks:
    def __init__(self):
        self.passed = 0
        self.failures = []

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failures.append(what)
        return ok


def viewer_rule_violations(node, path="root"):
    """Lichtblick parseJsonSchema rules: single types, objects with properties, arrays with
    items, integer enums with numeric oneOf consts, no $ref, no null."""
    out = []
    if not isinstance(node, dict):
        return [f"{path}: not an object"]
    if "$ref" in node:
        out.append(f"{path}: $ref")
    ty = node.get("type")
    if not isinstance(ty, str):
        return out + [f"{path}: type is not a single string: {ty!r}"]
    if ty == "object":
        props = node.get("properties")
        if not isinstance(props, dict):
            out.append(f"{path}: object without properties")
        else:
            for k, v in props.items():
                out += viewer_rule_violations(v, f"{path}.{k}")
    elif ty == "array":
        if "items" not in node:
            out.append(f"{path}: array without items")
        else:
            out += viewer_rule_violations(node["items"], path + "[]")
    elif ty == "integer":
        if "oneOf" in node and not all(
            isinstance(e.get("const"), int) for e in node["oneOf"]
        ):
            out.append(f"{path}: enum without numeric consts")
    elif ty not in ("boolean", "string", "number"):
        out.append(f"{path}: unsupported type {ty}")
    return out


def reject_constant(name):
    raise ValueError(f"non-finite JSON constant {name}")


def nulls(value, path=""):
    if value is None:
        yield path
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from nulls(v, f"{path}.{k}")
    elif isinstance(value, list):
        for v in value:
            yield from nulls(v, path + "[]")
    elif isinstance(value, float) and not math.isfinite(value):
        yield path


def stamp_ns(ts):
    return ts["sec"] * 1_000_000_000 + ts["nsec"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("log")
    ap.add_argument("--expect-status", choices=["ok", "failed", "interrupted", "any"], default="any")
    ap.add_argument("--validate-every", type=int, default=1,
                    help="validate every N-th message of each channel against its schema")
    args = ap.parse_args()
    c = Checks()

    with open(args.log, "rb") as f:
        raw = f.read()
    c.check(raw[:8] == MAGIC, "starts with the MCAP magic")
    c.check(raw[-8:] == MAGIC, "ends with the MCAP magic (finished file)")

    with open(args.log, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        header = reader.get_header()
        c.check(header.profile == "", f"header profile is '' (got {header.profile!r})")
        c.check(header.library.startswith("ridecontrol/"),
                f"header library names ridecontrol (got {header.library!r})")
        summary = reader.get_summary()
        if not c.check(summary is not None, "summary section present"):
            return report(c)
        stats = summary.statistics
        c.check(stats is not None, "statistics present")
        c.check(len(summary.chunk_indexes) >= 1, "chunk indexes present")
        c.check(len(summary.metadata_indexes) >= 2, "metadata indexes present")

        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        scenario = metadata.get("scenario")
        if c.check(scenario is not None, "scenario metadata present"):
            missing = [k for k in SCENARIO_KEYS if k not in scenario]
            c.check(not missing, f"scenario metadata keys present (missing {missing})")
        run = metadata.get("summary")
        if not c.check(run is not None, "summary metadata present"):
            return report(c)
        status = run.get("status")
        c.check(status in ("ok", "failed", "interrupted"),
                f"summary status ok/failed/interrupted (got {status!r})")
        if args.expect_status != "any":
            c.check(status == args.expect_status,
                    f"status {status!r}, expected {args.expect_status!r} "
                    f"(reason: {run.get('failure_reason')!r})")
        if status == "failed":
            c.check(bool(run.get("failure_reason")), "a failed run states its reason")
        logged = int(run["logged_steps"])
        log_every = int(run["log_every"])
        wave_every = run.get("wave_profile_every_steps", "none")

        # Channels and schemas.
        validators = {}
        topics = set()
        actuators = [a for a in scenario.get("actuators", "").split(",") if a] if scenario else []
        for cid, ch in summary.channels.items():
            c.check(ch.topic not in topics, f"{ch.topic}: one channel per topic")
            topics.add(ch.topic)
            c.check(ch.message_encoding == "json", f"{ch.topic}: message encoding json")
            sc = summary.schemas.get(ch.schema_id)
            if not c.check(ch.schema_id != 0 and sc is not None, f"{ch.topic}: has a schema"):
                continue
            c.check(sc.encoding == "jsonschema", f"{ch.topic}: schema encoding jsonschema")
            want = "catamaran." if ch.topic.startswith("/sim/") else "foxglove."
            c.check(sc.name.startswith(want), f"{ch.topic}: schema name {sc.name} is {want}*")
            doc = json.loads(sc.data)
            bad = viewer_rule_violations(doc)
            c.check(not bad, f"{ch.topic}: schema obeys the viewer rules {bad[:5]}")
            cls = jsonschema.validators.validator_for(doc, default=jsonschema.Draft202012Validator)
            cls.check_schema(doc)
            validators[cid] = cls(doc)
        expected_topics = {"/sim/motion", "/sim/actuators", "/sim/controller", "/sim/wave",
                           "/sim/forces", "/tf/hull", "/tf/actuators", "/viz/hull", "/log"}
        c.check(expected_topics <= topics, f"topics present (missing {expected_topics - topics})")

        frames = {"world", "hull", *actuators}
        counts = defaultdict(int)
        last = {}
        problems = defaultdict(list)
        total = 0
        for schema, ch, msg in reader.iter_messages(log_time_order=False):
            total += 1
            t = ch.topic
            n = counts[ch.id]
            counts[ch.id] += 1
            p = problems[t]
            try:
                value = json.loads(msg.data, parse_constant=reject_constant)
            except ValueError as e:
                p.append(f"message {n}: invalid JSON: {e}")
                continue
            bad = list(nulls(value))
            if bad:
                p.append(f"message {n}: null or non-finite at {bad[:3]}")
            if n % args.validate_every == 0:
                err = next(validators[ch.id].iter_errors(value), None) if ch.id in validators else None
                if err is not None:
                    p.append(f"message {n}: schema: {err.message} at {list(err.path)}")
            if msg.log_time != msg.publish_time:
                p.append(f"message {n}: log_time != publish_time")
            if ch.id in last and msg.log_time <= last[ch.id]:
                p.append(f"message {n}: time {msg.log_time} not after {last[ch.id]}")
            last[ch.id] = msg.log_time
            if isinstance(value, dict) and "timestamp" in value:
                if stamp_ns(value["timestamp"]) != msg.log_time:
                    p.append(f"message {n}: timestamp != log_time")
            if per_step(t):
                if msg.sequence != n * log_every:
                    p.append(f"message {n}: sequence {msg.sequence} != step {n * log_every}")
            if t.startswith("/sim/"):
                if round(value["t_s"] * 1e9) != msg.log_time:
                    p.append(f"message {n}: t_s {value['t_s']} != log_time {msg.log_time}")
            # /tf/hull: one transform world -> hull; /tf/actuators: hull -> each actuator,
            # in the order of the `actuators` metadata.
            if t == "/tf/hull":
                c_ok = schema.name == "foxglove.FrameTransform"
                transforms, want_frames = ([value] if c_ok else []), [("world", "hull")]
            elif t == "/tf/actuators":
                c_ok = schema.name == "foxglove.FrameTransforms"
                transforms = value.get("transforms", []) if c_ok else []
                want_frames = [("hull", a) for a in actuators]
            else:
                c_ok, transforms, want_frames = True, [], []
            if not c_ok:
                p.append(f"message {n}: schema {schema.name}")
            got_frames = [(tf["parent_frame_id"], tf["child_frame_id"]) for tf in transforms]
            if c_ok and got_frames != want_frames:
                p.append(f"message {n}: frames {got_frames}, expected {want_frames}")
            for tf in transforms:
                q = tf["rotation"]
                norm = math.sqrt(q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2 + q["w"] ** 2)
                if abs(norm - 1.0) > 1e-9:
                    p.append(f"message {n}: {tf['child_frame_id']} quaternion norm {norm!r}")
                if stamp_ns(tf["timestamp"]) != msg.log_time:
                    p.append(f"message {n}: {tf['child_frame_id']} timestamp != log_time")
            if schema.name == "foxglove.SceneUpdate":
                for e in value["entities"]:
                    if e["frame_id"] not in frames:
                        p.append(f"message {n}: entity {e['id']} on unknown frame {e['frame_id']}")
        for t in sorted(topics):
            p = problems.get(t, [])
            c.check(not p, f"{t}: messages check out ({len(p)} problems, first: {p[:3]})")

        by_topic = {ch.topic: counts[cid] for cid, ch in summary.channels.items()}
        for t in sorted(topics):
            if per_step(t):
                c.check(by_topic[t] == logged,
                        f"{t}: {by_topic[t]} messages, expected {logged} logged steps")
        c.check(by_topic.get("/viz/hull") == 1, "/viz/hull: one scene message")
        if wave_every != "none":
            want = -(-logged // int(wave_every))
            c.check(by_topic.get("/viz/wave") == want,
                    f"/viz/wave: {by_topic.get('/viz/wave')} messages, expected {want}")
        c.check(by_topic.get("/log", 0) >= 2, "/log: start and end lines")
        c.check(stats.message_count == total,
                f"statistics count {stats.message_count} == messages read {total}")
        c.check(all(stats.channel_message_counts.get(cid, 0) == counts[cid]
                    for cid in summary.channels), "per-channel statistics match")
        c.check(stats.message_start_time == 0, "messages start at t = 0")
        print(f"{args.log}: {total} messages, {logged} logged steps, status {status}, "
              f"t = {stats.message_start_time / 1e9:.3f} .. {stats.message_end_time / 1e9:.3f} s")
    return report(c)


def report(c):
    for f in c.failures:
        print(f"FAILED: {f}")
    print(f"check_mcap: {c.passed} passed, {len(c.failures)} failed")
    return 0 if not c.failures else 1


if __name__ == "__main__":
    sys.exit(main())
