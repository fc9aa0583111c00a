#!/usr/bin/env python3
# make_seeds.py: writes the seed corpora fuzz/corpus/<target>/ (and the known crashers of issue 10
# under corpus/<target>/regressions/) from the documented methods, the config, the gallery's loop
# objects and sample tables. Deterministic; rerun after changing it. Fuzzer-found inputs are
# added by hand (renamed) and are not touched by this script.
import glob
import json
import math
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")
BIG = "9" * 309  # an integer of 309 digits: beyond every double


def put(target, name, data, regression=False):
    d = os.path.join(CORPUS, target, "regressions" if regression else "")
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def req(method, params=None, id_=1):
    r = {"jsonrpc": "2.0", "method": method, "id": id_}
    if params is not None:
        r["params"] = params
    return json.dumps(r, separators=(",", ":")) + "\n"


def note(method, params=None):
    r = {"jsonrpc": "2.0", "method": method}
    if params is not None:
        r["params"] = params
    return json.dumps(r, separators=(",", ":")) + "\n"


# ---- request: one client's byte stream (lines) ----
frame = {"centre_x_nm": 10, "centre_y_nm": -10, "size_x_nm": 500, "size_y_nm": 400,
         "angle_deg": 30, "pixels_per_line": 64, "lines": 32, "line_rate_hz": 4,
         "backward_speed_ratio": 2, "overscan": 0.1}
loop = {"a": 31.26, "bx": 299.91, "by": 953.93, "dalpha1_rad": -1.4624, "dalpha2_rad": -0.3873,
        "m": 1, "n": 5}
drive = [300 * math.sin(2 * math.pi * k / 40) for k in range(40)]
disp = [950 * math.sin(2 * math.pi * k / 40 + 0.2) for k in range(40)]
valid = {
    "server_info": req("server.info"),
    "status_get": req("status.get"),
    "scan_start": req("scan.start"),
    "scan_stop": req("scan.stop"),
    "scan_pause_resume": req("scan.pause") + req("scan.resume", None, 2),
    "frame_get": req("scan.frame.get"),
    "frame_set": req("scan.frame.set", frame),
    "frame_set_tip_speed": req("scan.frame.set", {"tip_speed_nm_s": 2000}),
    "mode_get": req("scan.mode.get"),
    "mode_raster_idle": req("scan.mode.set", {"mode": "raster_idle", "idle_speed_ratio": 4}),
    "mode_circle": req("scan.mode.set", {"mode": "circle"}),
    "mode_spiral_small": req("scan.mode.set", {"mode": "spiral", "spiral_turns": 4,
                                               "spiral_constant_linear_speed": False}),
    "mode_cycloid": req("scan.mode.set", {"mode": "cycloid", "cycloid_radius": 0.2}),
    "move_to": req("move.to", {"x_nm": 100, "y_nm": -50, "speed_nm_s": 2000, "approach_deg": 0,
                               "approach_nm": 50, "settle_s": 0}),
    "model_get": req("model.get"),
    "model_set": req("model.set", {"x": loop, "y": loop, "minor_split_exponent": 1.5}),
    "model_set_hce_off": req("model.set", {"hce_enabled": False}),
    "profiles_list": req("model.profiles", {"action": "list"}),
    "profiles_save_select_delete": req("model.profiles", {"action": "save", "name": "warm",
                                                          "description": "330 K"})
    + req("model.profiles", {"action": "select", "name": "default"}, 2)
    + req("model.profiles", {"action": "delete", "name": "warm"}, 3),
    "model_fit": req("model.fit", {"axis": "x", "drive_V": drive, "displacement_nm": disp,
                                   "model": "1995", "m": 1, "n": 5, "apply": False}),
    "drift_get": req("drift.get"),
    "drift_set_velocity": req("drift.set", {"velocity_nm_s": {"x": 0.5, "y": -0.2}}),
    "drift_set_table": req("drift.set", {"table": [{"t_s": 0, "x_nm": 0, "y_nm": 0},
                                                   {"t_s": 10, "x_nm": 5, "y_nm": -3}]}),
    "drift_set_offset": req("drift.set", {"offset_nm": {"x": 3, "y": 4}}),
    "limits_get": req("limits.get"),
    "limits_set": req("limits.set", {"z": {"max_V": 5, "min_V": -5}, "centre_slew_nm_s": 5000}),
    "state_reset": req("state.reset"),
    "emergency_stop_fault_reset": req("emergency_stop") + req("fault.reset", None, 2),
    "subscribe": req("status.subscribe", {"rate_hz": 10}) + req("status.unsubscribe", None, 2),
    "batch": json.dumps([{"jsonrpc": "2.0", "method": "status.get", "id": 1},
                         {"jsonrpc": "2.0", "method": "scan.frame.get", "id": "two"},
                         {"jsonrpc": "2.0", "method": "drift.get"}]) + "\n",
    "batch_empty": "[]\n",
    "batch_of_garbage": "[1,\"x\",null,{}]\n",
    "notification": note("scan.frame.set", {"size_x_nm": 800}),
    "notification_unknown": note("no.such.method"),
    "unknown_method": req("no.such.method", {"a": 1}),
    "wrong_types": req("scan.frame.set", {"pixels_per_line": "many", "lines": True}),
    "out_of_range": req("scan.frame.set", {"pixels_per_line": 0, "angle_deg": 1e300}),
    "negative_size": req("scan.frame.set", {"size_x_nm": -1}),
    "unknown_field": req("limits.set", {"w": {"max_V": 1}}),
    "params_array": req("status.get", [1, 2]),
    "id_string": req("status.get", None, "abc"),
    "id_null": req("status.get", None, None),
    "id_big_int": '{"jsonrpc":"2.0","method":"status.get","id":18446744073709551615}\n',
    "id_negative": '{"jsonrpc":"2.0","method":"status.get","id":-9223372036854775808}\n',
    "id_exponent": '{"jsonrpc":"2.0","method":"status.get","id":1E2}\n',
    "duplicate_keys": '{"jsonrpc":"2.0","method":"status.get","method":"scan.start","id":1}\n',
    "nan_literal": '{"jsonrpc":"2.0","method":"scan.frame.set","params":{"size_x_nm":NaN},"id":1}\n',
    "infinity_literal": '{"jsonrpc":"2.0","method":"move.to","params":{"x_nm":Infinity,"y_nm":0},"id":1}\n',
    "truncated": '{"jsonrpc":"2.0","method":"status.g',
    "no_newline_last": req("status.get").rstrip("\n"),
    "crlf_lines": req("status.get").replace("\n", "\r\n") + req("drift.get", None, 2).replace("\n", "\r\n"),
    "blank_lines": "\n  \t\n" + req("status.get") + "\n\n",
    "nul_in_line": req("status.get").rstrip("\n") + "\x00" + req("scan.start", None, 2),
    "nul_alone": "\x00\n",
    "invalid_utf8_method": b'{"jsonrpc":"2.0","method":"\xff\xfe","id":1}\n',
    "invalid_utf8_name": b'{"jsonrpc":"2.0","method":"model.profiles","params":{"action":"save","name":"\xc3\x28"},"id":1}\n',
    "overlong_utf8": b'{"jsonrpc":"2.0","method":"status.get","id":"\xc0\xaf"}\n',
    "not_jsonrpc": '{"jsonrpc":"1.0","method":"status.get","id":1}\n',
    "extra_member": '{"jsonrpc":"2.0","method":"status.get","id":1,"x":2}\n',
    "scalar": "42\n",
    "string": '"hello"\n',
    "tiny_number": req("status.subscribe", {"rate_hz": 1e-300}),
    "frame_pixels_one": req("scan.frame.set", {"pixels_per_line": 1, "lines": 1}),
    "frame_beyond_range": req("scan.frame.set", {"size_x_nm": 1e9, "size_y_nm": 1e9}),
    "model_even_m": req("model.set", {"x": {"m": 2}}),
    "model_family_refused": req("model.set", {"x": {"family": "backlash", "a": 0.2, "bx": 0.6, "by": 0.8}}),
    "fit_short": req("model.fit", {"axis": "y", "drive_V": [1, 2, 3], "displacement_nm": [1, 2, 3]}),
    "sequence_scan": req("scan.frame.set", {"pixels_per_line": 32, "lines": 8}) + req("scan.start", None, 2)
    + req("status.get", None, 3) + req("scan.pause", None, 4) + req("scan.stop", None, 5),
}
for name, text in valid.items():
    put("request", name, text)

# Issue 10 H1: a number beyond a double aborts the daemon today.
crash_requests = {
    "h1_bare_1e400": "1e400\n",
    "h1_bare_minus_1e400": "-1e400\n",
    "h1_bare_2e308": "2e308\n",
    "h1_id_1e400": '{"jsonrpc":"2.0","method":"status.get","id":1e400}\n',
    "h1_id_309_digits": '{"jsonrpc":"2.0","method":"status.get","id":%s}\n' % BIG,
    "h1_params_1e400": '{"jsonrpc":"2.0","method":"scan.frame.set","params":{"size_x_nm":1e400},"id":1}\n',
    "h1_params_309_digits": '{"jsonrpc":"2.0","method":"scan.frame.set","params":{"lines":%s},"id":1}\n' % BIG,
    "h1_params_minus_1e400": '{"jsonrpc":"2.0","method":"move.to","params":{"x_nm":-1e400,"y_nm":0},"id":1}\n',
    "h1_batch_element_2e308": '[{"jsonrpc":"2.0","method":"status.get","id":1},2e308]\n',
    "h1_batch_element_309_digits": "[%s]\n" % BIG,
    "h1_after_valid_line": req("status.get") + "1e400\n",
    "h1_notification_1e400": '{"jsonrpc":"2.0","method":"status.get","params":[1e400]}\n',
}
for name, text in crash_requests.items():
    put("request", name, text, regression=True)

# ---- config ----
with open(os.path.join(ROOT, "config", "spmscand.json")) as f:
    cfg_text = f.read()
cfg = json.loads(cfg_text)
put("config", "spmscand.json", cfg_text)
put("config", "empty_object.json", "{}")
put("config", "empty", "")
put("config", "not_object.json", "[1,2]")


def cfg_variant(name, mutate, regression=False, raw=None):
    c = json.loads(cfg_text)
    mutate(c)
    text = json.dumps(c, indent=1)
    if raw:
        text = text.replace(raw[0], raw[1], 1)
    put("config", name, text, regression)


cfg_variant("null_driver.json", lambda c: c["driver"].update(name="null"))
cfg_variant("tcp_enabled.json", lambda c: c.setdefault("api", {}).update(
    tcp={"enabled": True, "address": "127.0.0.1", "port": 7766}))
cfg_variant("tcp_any.json", lambda c: c.setdefault("api", {}).update(
    tcp={"enabled": True, "address": "0.0.0.0", "port": 7766}))
cfg_variant("rate_too_high.json", lambda c: c["engine"].update(sample_rate_hz=5e6))
cfg_variant("negative_limits.json", lambda c: c["limits"]["x"].update(min_V=10, max_V=-10))
cfg_variant("unknown_key.json", lambda c: c.update(zoom=2))
cfg_variant("wrong_type.json", lambda c: c["engine"].update(period_s="fast"))
cfg_variant("pixels_zero.json", lambda c: c["defaults"]["frame"].update(pixels_per_line=0))
cfg_variant("angle_1e300.json", lambda c: c["defaults"]["frame"].update(angle_deg=1e300))
cfg_variant("mode_spiral.json", lambda c: c["defaults"].update(mode={"mode": "spiral", "spiral_turns": 8}))
cfg_variant("profile_missing.json", lambda c: c["defaults"].update(profile="nope"))
cfg_variant("profile_even_m.json", lambda c: c["profiles"]["default"]["x"].update(m=2))
cfg_variant("narrow_limits.json", lambda c: c["limits"]["x"].update(min_V=-1, max_V=1))
put("config", "duplicate_keys.json", cfg_text.replace('"engine": {', '"engine": {"period_s": 0.002, ', 1))
put("config", "nan_literal.json", cfg_text.replace('"period_s": 0.001', '"period_s": NaN', 1))
put("config", "truncated.json", cfg_text[: len(cfg_text) // 2])
put("config", "invalid_utf8.json", cfg_text.encode().replace(b'"default"', b'"\xff\xfe"', 1))
cfg_variant("h1_sample_rate_1e400.json", lambda c: None, True, ('100000', '1e400'))
cfg_variant("h1_park_minus_1e400.json", lambda c: None, True, ('"park_V": 0', '"park_V": -1e400'))
cfg_variant("h1_lines_309_digits.json", lambda c: None, True, ('"lines": 128', '"lines": ' + BIG))
cfg_variant("h1_unknown_key_2e308.json", lambda c: c.update(zoom="@@"), True, ('"@@"', '2e308'))

# ---- tunables (the sections persisted by the methods) ----
tun = {
    "frame": {"size_x_nm": 500, "pixels_per_line": 64, "lines": 32},
    "mode": {"mode": "spiral", "spiral_turns": 4, "spiral_constant_linear_speed": True,
             "idle_speed_ratio": 4, "cycloid_radius": 0.1},
    "drift": {"velocity_nm_s": {"x": 0.5, "y": -0.2}, "table": [{"t_s": 0, "x_nm": 1, "y_nm": 2}]},
    "model": {"x": loop, "y": loop, "minor_split_exponent": 1.0},
    "hce_enabled": False,
    "profile": "warm",
    "profiles": {"warm": {"description": "330 K", "x": loop, "y": loop, "minor_split_exponent": 1.0}},
    "limits": {"x": {"min_V": -100, "max_V": 100, "slew_V_per_s": 1000, "park_V": 0},
               "centre_slew_nm_s": 100},
}
put("tunables", "all_sections.json", json.dumps(tun, indent=1))
for k, v in tun.items():
    put("tunables", "only_%s.json" % k, json.dumps({k: v}))
put("tunables", "empty_object.json", "{}")
put("tunables", "empty", "")
put("tunables", "array.json", "[]")
put("tunables", "truncated.json", json.dumps(tun)[:100])
put("tunables", "wrong_types.json", json.dumps({"frame": {"lines": "x"}, "mode": 3, "profiles": []}))
put("tunables", "limits_wider_than_hard.json", json.dumps({"limits": {"x": {"max_V": 1e6, "min_V": -1e6}}}))
put("tunables", "negative_lines.json", json.dumps({"frame": {"size_x_nm": 400, "lines": -1}}))
put("tunables", "profile_unknown.json", json.dumps({"profile": "nope"}))
put("tunables", "nan_literal.json", '{"frame":{"size_x_nm":NaN}}')
put("tunables", "duplicate_keys.json", '{"frame":{"lines":4},"frame":{"lines":8}}')
put("tunables", "h1_frame_1e400.json", '{"frame":{"size_x_nm":1e400}}', True)
put("tunables", "h1_limits_minus_1e400.json", '{"limits":{"x":{"min_V":-1e400}}}', True)
put("tunables", "h1_profiles_309_digits.json", '{"profiles":{"a":{"x":{"a":%s}}}}' % BIG, True)

# ---- loop_params: every loop object of the gallery and the schema's forms ----
n = 0
for path in sorted(glob.glob(os.path.join(ROOT, "docs", "img", "gallery", "params", "*.json"))):
    with open(path) as f:
        doc = json.load(f)
    items = doc if isinstance(doc, list) else [doc]
    base = os.path.splitext(os.path.basename(path))[0]
    for i, item in enumerate(items):
        put("loop_params", "%s_%d.json" % (base, i), json.dumps(item))
        n += 1
put("loop_params", "smooth_default.json", json.dumps(loop))
put("loop_params", "smooth_all_keys.json", json.dumps(dict(loop, x0=1, y0=-1, dalpha3_rad=0.1,
    rotation_theta_rad=0.05, skew_kappa_rad=0.01, skew_theta_rad=0.02, y_abs=False, y_power=1)))
put("loop_params", "composite.json", json.dumps({"terms": [{"weight": 0.5, "loop": loop},
                                                           {"weight": 0.5, "loop": dict(loop, n=3)}]}))
put("loop_params", "empty_object.json", "{}")
put("loop_params", "even_m.json", json.dumps({"m": 2}))
put("loop_params", "negative_bx.json", json.dumps({"bx": -1}))
put("loop_params", "unknown_key.json", json.dumps({"zoom": 1}))
put("loop_params", "unknown_family.json", json.dumps({"family": "nope"}))
put("loop_params", "nan_literal.json", '{"a":NaN}')
put("loop_params", "duplicate_keys.json", '{"a":1,"a":2}')
put("loop_params", "huge_power.json", json.dumps({"n": 1e9, "m": 99}))
put("loop_params", "h1_a_1e400.json", '{"a":1e400}', True)
put("loop_params", "h1_family_bx_309_digits.json", '{"family":"backlash","a":0.2,"bx":%s,"by":0.8}' % BIG, True)

# ---- fit_input: measured-points tables ----
rows = [(k * 0.01, drive[k], disp[k]) for k in range(40)]
put("fit_input", "t_x_y_comma.csv", "t,x,y\n" + "".join("%g,%g,%g\n" % r for r in rows))
put("fit_input", "semicolon.csv", "# a comment\nt;y;x\n" + "".join("%g;%g;%g\n" % (r[0], r[2], r[1]) for r in rows))
put("fit_input", "whitespace.txt", "".join("%g\t%g  %g\r\n" % r for r in rows))
put("fit_input", "quoted_header.csv", '"time","drive","disp"\n' + "".join('"%g","%g","%g"\n' % r for r in rows))
put("fit_input", "empty_cells.csv", "x,y\n1,\n,2\n3,4\n")
put("fit_input", "ragged.csv", "x,y\n1,2\n3,4,5\n")
put("fit_input", "not_finite.csv", "x,y\n1,inf\nnan,2\n1e400,3\n")
put("fit_input", "text_cell.csv", "x,y\n1,2\n3,four\n")
put("fit_input", "header_only.csv", "x,y\n")
put("fit_input", "empty", "")
put("fit_input", "constant_columns.csv", "x,y\n" + "1,2\n" * 30)
put("fit_input", "plus_minus_signs.csv", "x,y\n+1,-2\n+-3,4\n")
put("fit_input", "nul_bytes.csv", "x,y\n1,2\x00\n3,4\n")
put("fit_input", "309_digits.csv", "x,y\n%s,1\n" % BIG)
# fit_input regressions: overflowing, underflowing and non-finite cells, an empty file, a cut row
put("fit_input", "h1_cell_1e400.csv", "x,y\n1,2\n1e400,3\n2,4\n-1e400,5\n", True)
put("fit_input", "h1_cell_309_digits.csv", "x,y\n1,2\n2,%s\n3,4\n" % BIG, True)
put("fit_input", "nan_inf_column.csv", "x,y\nnan,1\nNaN,2\n-nan,3\ninf,4\n", True)
put("fit_input", "underflow_cells.csv", "x,y\n1,1e-400\n2,4.9e-324\n3,2.2250738585072014e-308\n", True)
put("fit_input", "empty_file", "", True)
put("fit_input", "truncated_row.csv", "x;y\n1;", True)
print("loop objects from the gallery:", n)

# ---- output_page: the persisted-output page (daemon/engine/output_page.cpp's Layout, version 1,
# native little-endian; CRC-32 of the bytes before the crc field), padded to one 4096-byte page ----

def page(seq, volts, state=0, fault=0, amp=0, parked=1, clean=0, pid=4242, magic=0x50474F53,
         version=1, size=112):
    head = struct.pack("<IHHQQ16sqQqq3d5B3x", magic, version, size, seq, pid, bytes(range(16)),
                       1_700_000_000_000_000_000, 123456, 5_000_000_000, 1_700_000_001_000_000_000,
                       *volts, state, fault, amp, parked, clean)
    rec = head + struct.pack("<I4x", zlib.crc32(head))
    assert len(rec) == 112
    return rec + bytes(4096 - len(rec))


put("output_page", "clean_idle_parked", page(2, (0.0, 0.0, 0.0), clean=1))
put("output_page", "crashed_scanning", page(1000, (24.0, -117.0, 3.5), state=3, amp=1, parked=0))
put("output_page", "crashed_fault_limit", page(8, (99999.0, -5.0, 0.0), state=7, fault=5, amp=1, parked=0))
put("output_page", "torn_odd_sequence", page(7, (1.0, 2.0, 3.0), parked=0))
put("output_page", "foreign_version", page(2, (0.0, 0.0, 0.0), version=2))
put("output_page", "record_only", page(4, (-1.0, 1.0, 0.5), state=5, parked=0)[:112])
# output_page regressions: pages with a valid CRC whose values must still be refused (never
# trusted), and a record one byte short.
put("output_page", "nan_volts_valid_crc", page(2, (float("nan"), 0.0, 0.0), parked=0), True)
put("output_page", "inf_volts_valid_crc", page(2, (0.0, float("-inf"), 0.0), parked=0), True)
put("output_page", "volts_1e300_valid_crc", page(2, (0.0, 0.0, 1e300), parked=0), True)
put("output_page", "state_200_valid_crc", page(2, (1.0, 1.0, 1.0), state=200, parked=0), True)
put("output_page", "fault_99_valid_crc", page(2, (1.0, 1.0, 1.0), state=7, fault=99), True)
put("output_page", "flag_byte_2_valid_crc", page(2, (1.0, 1.0, 1.0), amp=2, parked=0), True)
put("output_page", "record_one_byte_short", page(2, (1.0, 1.0, 1.0), parked=0)[:111], True)
