"""Hostile and sloppy study files, as a Python list: the tests write them into tmp_path.

Each entry is (id, content, line): ``content`` is the file's bytes (or text, written as
UTF-8) and ``line`` the line the error must name, ``None`` for "some line" and ``False`` for
a file-level problem (empty, too big: the file is named without a line).
"""

from __future__ import annotations

GOOD = """\
name: hostile
kind: free_vibration
model:
  inertia: 748.199 kg*mm^2
  damping: 22 N*mm*s/rad
  torque: {law: polynomial, a: 1373.4157 N*mm/rad, y: 1926.1543 N*mm/rad^3}
  gravity: {mode: exact, mass: 0.05138 kg, length: 93.2 mm}
initial: {theta: 0.01, omega: 0}
simulation: {t_end: 1, dt: 0.01}
"""
# line numbers in GOOD: name 1, kind 2, model 3, inertia 4, damping 5, torque 6, gravity 7, initial 8, simulation 9

SWEEP = GOOD + "sweep:\n  parameters:\n"  # the parameters start on line 12


def _sub(old: str, new: str) -> str:
    assert old in GOOD, old
    return GOOD.replace(old, new, 1)


def _nested_flow(depth: int, opener: str = "[", closer: str = "]") -> str:
    return GOOD + "notes: " + opener * depth + closer * depth + "\n"


def _laughs(levels: int = 9, width: int = 10, as_map: bool = False) -> str:
    out = ["name: lol", "kind: free_vibration", 'a0: &a0 "lol"']
    for i in range(1, levels + 1):
        refs = ", ".join(f"*a{i - 1}" for _ in range(width))
        body = "{" + ", ".join(f"k{j}: *a{i - 1}" for j in range(width)) + "}" if as_map else f"[{refs}]"
        out.append(f"a{i}: &a{i} {body}")
    out.append(f"notes: *a{levels}")
    return "\n".join(out) + "\n"


def _block_nesting(depth: int) -> str:
    lines = [GOOD.rstrip("\n"), "notes:"]
    lines += ["  " * (i + 1) + f"k{i}:" for i in range(depth)]
    return "\n".join(lines) + " 1\n"


ENCODING = [
    ("latin1_name", GOOD.replace("name: hostile", "name: hostil\xe9").encode("latin-1"), 1),
    ("latin1_notes_line10", (GOOD + "notes: caf\xe9\n").encode("latin-1"), 10),
    ("utf16_le_bom", "\ufeff".encode("utf-16-le") + GOOD.encode("utf-16-le"), 1),
    ("utf16_be_bom", "\ufeff".encode("utf-16-be") + GOOD.encode("utf-16-be"), 1),
    ("utf32_le_bom", "\ufeff".encode("utf-32-le") + GOOD.encode("utf-32-le"), 1),
    ("utf16_le_no_bom", GOOD.encode("utf-16-le"), 1),
    ("utf16_be_no_bom", GOOD.encode("utf-16-be"), 1),
    ("overlong_slash", GOOD.encode() + b"notes: \xc0\xaf\n", 10),
    ("lone_continuation", GOOD.encode() + b"notes: \x80\n", 10),
    ("truncated_multibyte_eof", GOOD.encode() + b"notes: \xe2\x82", 10),
    ("encoded_surrogate", GOOD.encode() + b"notes: \xed\xa0\x80\n", 10),
    ("invalid_byte_ff", b"\xff" + GOOD.encode(), 1),
    ("cp1252_quotes_line5", _sub("  damping: 22 N*mm*s/rad", "  damping: \u201c22 N*mm*s/rad\u201d").encode("cp1252"), 5),
    ("nul_in_value", _sub("name: hostile", "name: host\x00ile"), 1),
    ("nul_at_start", "\x00" + GOOD, 1),
    ("nul_line7", _sub("  gravity:", "  gra\x00vity:"), 7),
    ("ctrl_01", _sub("  damping:", "  dam\x01ping:"), 5),
    ("escape_sequence", GOOD + "notes: \x1b[31mred\x1b[0m\n", 10),
    ("del_char", GOOD + "notes: a\x7fb\n", 10),
    ("c1_csi", GOOD + "notes: a\x9bb\n", 10),
    ("bidi_override", GOOD + "notes: \u202egnirts\n", 10),
    ("bidi_isolate", _sub("name: hostile", "name: hostile\u2066x"), 1),
    ("form_feed", GOOD + "\x0cnotes: x\n", 10),
    ("vertical_tab", GOOD + "notes: a\x0bb\n", 10),
    ("backspace", _sub("kind: free_vibration", "kind: free_vibration\x08"), 2),
    ("noncharacter_fffe", GOOD + "notes: \ufffe\n", 10),
]

EMPTY = [
    ("empty", b"", False),
    ("whitespace_only", "   \n\n\t\n", False),
    ("comments_only", "# a study\n# nothing here\n", False),
    ("utf8_bom_only", b"\xef\xbb\xbf", False),
    ("document_end_only", "...\n", False),
    ("newlines_only", "\n" * 50, False),
]

STRUCTURE = [
    ("document_start_only", "---\n", 1),
    ("top_level_list", "- name: x\n- kind: y\n", 1),
    ("top_level_scalar", "just some words\n", 1),
    ("top_level_number", "42\n", 1),
    ("two_documents", GOOD + "---\n" + GOOD, 10),
    ("unclosed_flow", _sub("initial: {theta: 0.01, omega: 0}", "initial: {theta: 0.01, omega: 0"), None),
    ("unclosed_quote", _sub("name: hostile", 'name: "hostile'), None),
    ("bad_indent", _sub("  damping: 22 N*mm*s/rad", "    damping: 22 N*mm*s/rad"), 5),
    ("tab_indent", _sub("  damping:", "\tdamping:"), 5),
    ("duplicate_key", GOOD + "name: again\n", 10),
    ("duplicate_nested_key", _sub("  damping: 22 N*mm*s/rad", "  damping: 22 N*mm*s/rad\n  damping: 0"), 6),
    ("complex_key", GOOD + "? [a, b]\n: 1\n", 10),
    ("mapping_as_key", GOOD + "{a: 1}: 2\n", 10),
    ("undefined_alias", GOOD + "notes: *nowhere\n", 10),
    ("yaml_directive_2", "%YAML 2.0\n---\n" + GOOD, 1),
    ("stray_colon", GOOD + "notes: a: b\n", 10),
    ("merge_of_scalar", GOOD + "x: &s hello\ny:\n  <<: *s\n", 12),
    ("bare_dash_mix", GOOD + "- item\n", 10),
    ("null_key", GOOD + "~: 1\n", 10),
    ("bool_key", GOOD + "true: 1\n", 10),
]

TAGS = [
    ("include_tag", GOOD + "notes: !include other.yaml\n", 10),
    ("python_name", GOOD + "notes: !!python/name:os.system\n", 10),
    ("python_apply", "!!python/object/apply:os.system ['echo pwned']\n", 1),
    ("python_object_map", _sub("model:\n", "model: !!python/object:runner.study.schema.JointSpec\n"), 3),
    ("python_module", GOOD + "notes: !!python/module:os\n", 10),
    ("ruby_tag", GOOD + "notes: !ruby/object:Gem {}\n", 10),
    ("binary_tag", GOOD + "notes: !!binary aGVsbG8=\n", 10),
    ("set_tag", GOOD + "notes: !!set {a, b}\n", 10),
    ("omap_tag", GOOD + "notes: !!omap [a: 1]\n", 10),
    ("pairs_tag", GOOD + "notes: !!pairs [a: 1]\n", 10),
    ("verbatim_tag", GOOD + "notes: !<tag:example.com,2000:x> y\n", 10),
    ("custom_seq_tag", GOOD + "notes: !list [1, 2]\n", 10),
    ("tag_directive", "%TAG !e! tag:example.com,2000:\n---\n" + GOOD + "notes: !e!thing x\n", 12),
    ("bad_int_tag", _sub("N*mm/rad^3}", "N*mm/rad^3}\n  extra: !!int abc"), 7),
    ("bad_float_tag", GOOD + "notes: !!float twelve\n", 10),
    ("bad_timestamp_tag", GOOD + "notes: !!timestamp 2020-13-45\n", 10),
    ("bad_bool_tag", GOOD + "notes: !!bool maybe\n", 10),
    ("tag_on_key", GOOD + "!include x: 1\n", 10),
]

SIZES = [
    ("name_50MB", "name: " + "x" * (50 << 20) + "\nkind: free_vibration\n", False),
    ("file_2MB_notes", GOOD + "notes: " + "x" * (2 << 20) + "\n", False),
    ("name_20k", _sub("name: hostile", "name: " + "x" * 20_000), 1),
    ("notes_500k", GOOD + "notes: " + "word " * 100_000 + "\n", 10),
    ("quoted_key_20k", GOOD + '"' + "k" * 20_000 + '": 1\n', 10),
    ("unit_string_20k", _sub("748.199 kg*mm^2", "748.199 " + "kg*" * 7000 + "kg"), 4),
    ("deep_flow_list_10000", _nested_flow(10_000), 10),
    ("deep_flow_map_10000", GOOD + "notes: " + "{a: " * 10_000 + "1" + "}" * 10_000 + "\n", 10),
    ("deep_flow_list_100", _nested_flow(100), 10),
    ("deep_block_200", _block_nesting(200), None),
    ("billion_laughs_lists", _laughs(), None),
    ("billion_laughs_maps", _laughs(as_map=True), None),
    ("laughs_in_sweep", _laughs(6, 12).replace("notes: *a6", "sweep: {parameters: {model.damping: *a6}}"), None),
    ("recursive_alias_list", GOOD + "notes: &a [*a]\n", 10),
    ("recursive_alias_map", GOOD + "notes: &a {x: *a}\n", 10),
    ("many_values_300k", GOOD + "notes: [" + "1," * 300_000 + "1]\n", 10),
    ("many_keys_60k", GOOD + "notes: {" + ", ".join(f"k{i}: {i}" for i in range(60_000)) + "}\n", 10),
]

NUMBERS = [
    ("inertia_inf", _sub("748.199 kg*mm^2", ".inf"), 4),
    ("inertia_minus_inf", _sub("748.199 kg*mm^2", "-.inf"), 4),
    ("inertia_nan", _sub("748.199 kg*mm^2", ".nan"), 4),
    ("inertia_1e400_unit", _sub("748.199 kg*mm^2", '"1e400 kg*m^2"'), 4),
    ("inertia_1e400_plain", _sub("748.199 kg*mm^2", "1e400"), 4),
    ("inertia_overflow_after_conversion", _sub("748.199 kg*mm^2", "1e307 kg*km^2"), 4),
    ("inertia_nan_string", _sub("748.199 kg*mm^2", '"nan"'), 4),
    ("inertia_inf_string", _sub("748.199 kg*mm^2", '"inf"'), 4),
    ("damping_minus_inf_unit", _sub("22 N*mm*s/rad", "-inf N*mm*s/rad"), 5),
    ("stiffness_nan", _sub("a: 1373.4157 N*mm/rad", "a: .nan"), 6),
    ("cubic_nan_string", _sub("y: 1926.1543 N*mm/rad^3", 'y: "NaN"'), 6),
    ("theta_nan", _sub("theta: 0.01", "theta: .nan"), 8),
    ("omega_inf_string", _sub("omega: 0", 'omega: "inf"'), 8),
    ("t_end_inf", _sub("t_end: 1", "t_end: .inf"), 9),
    ("dt_underflow_zero", _sub("dt: 0.01", "dt: 1e-400"), 9),
    ("rtol_nan_string", _sub("dt: 0.01}", 'dt: 0.01, rtol: "nan"}'), 9),
    ("theta_bound_inf", _sub("dt: 0.01}", "dt: 0.01, theta_bound: .inf}"), 9),
    ("gravity_mass_nan", _sub("mass: 0.05138 kg", "mass: .NaN"), 7),
    ("huge_int_mass", _sub("mass: 0.05138 kg", "mass: " + "9" * 400), 7),
    ("int_5000_digits", _sub("mass: 0.05138 kg", "mass: " + "1" * 5000), 7),
    ("int_2_pow_70", _sub("t_end: 1", f"t_end: {2 ** 70}"), 9),
    ("hex_huge", _sub("t_end: 1", "t_end: 0x" + "f" * 40), 9),
    ("sweep_list_nan", SWEEP + "    model.damping: [0.1, .nan]\n", 12),
    ("sweep_range_1e400", SWEEP + "    model.inertia: {start: 1 kg*m^2, stop: 1e400 kg*m^2, num: 3}\n", 12),
    ("sweep_range_inf", SWEEP + "    model.damping: {start: 0, stop: .inf, num: 3}\n", 12),
    ("sweep_range_num_huge", SWEEP + "    model.damping: {start: 0, stop: 1, num: 1e30}\n", 12),
    ("time_limit_nan", _sub("dt: 0.01}", "dt: 0.01, time_limit: .nan}"), 9),
]

UNITS = [
    ("unit_without_number", _sub("748.199 kg*mm^2", "kg*m^2"), 4),
    ("unit_power_tower", _sub("748.199 kg*mm^2", '"9**9**9 kg*m^2"'), 4),
    ("unit_power_tower_in_unit", _sub("748.199 kg*mm^2", '"1 kg*m^9**9**9"'), 4),
    ("unit_caret_tower", _sub("748.199 kg*mm^2", '"1 kg*m^9^9^9"'), 4),
    ("unit_huge_power", _sub("748.199 kg*mm^2", '"1 kg*m^99999999"'), 4),
    ("unit_arithmetic", _sub("748.199 kg*mm^2", '"2*3 kg*m^2"'), 4),
    ("unit_number_inside", _sub("748.199 kg*mm^2", '"1 kg*1000000*m^2"'), 4),
    ("unit_plus", _sub("748.199 kg*mm^2", '"1 kg*m^2 + 5 kg*m^2"'), 4),
    ("unit_unknown", _sub("22 N*mm*s/rad", "22 blorps"), 5),
    ("unit_wrong_dimension", _sub("22 N*mm*s/rad", "22 N*mm"), 5),
    ("unit_python_call", _sub("748.199 kg*mm^2", "\"__import__('os') kg\""), 4),
    ("unit_semicolon", _sub("748.199 kg*mm^2", '"1 kg;m"'), 4),
    ("unit_fractional_power", _sub("748.199 kg*mm^2", '"1 kg*m^2.5"'), 4),
    ("unit_only_number_word", _sub("22 N*mm*s/rad", "twenty-two N*mm*s/rad"), 5),
    ("unit_power_of_group_tower", _sub("748.199 kg*mm^2", '"1 ((((m^12)^12)^12)^12)^12"'), 4),
    ("unit_prefix_overflow", _sub("748.199 kg*mm^2", '"1e300 Yg*Ym^2"'), 4),
    ("unit_numeric_tail", _sub("22 N*mm*s/rad", "22 N*mm*s/rad 7"), 5),
    ("unit_long", _sub("748.199 kg*mm^2", "1 " + "kg*m^2/" * 20 + "kg"), 4),
]

KEYS = [
    ("misspelled_top_key", _sub("simulation:", "simulaton:"), 9),
    ("misspelled_model", _sub("model:", "modle:"), 3),
    ("misspelled_nested", _sub("  inertia:", "  intertia:"), 4),
    ("misspelled_kind", _sub("kind: free_vibration", "kind: free_vibratoin"), 2),
    ("kind_missing", _sub("kind: free_vibration\n", ""), 1),
    ("kind_list", _sub("kind: free_vibration", "kind: [free_vibration]"), 2),
    ("misspelled_law", _sub("law: polynomial", "law: polynomal"), 6),
    ("misspelled_method", _sub("dt: 0.01}", "dt: 0.01, method: dop835}"), 9),
    ("misspelled_gravity_mode", _sub("mode: exact", "mode: exakt"), 7),
    ("capitalised_name_key", _sub("name: hostile", "Name: hostile"), 1),
    ("name_escape", _sub("name: hostile", "name: ../../etc"), 1),
    ("name_number", _sub("name: hostile", "name: 123"), 1),
    ("sweep_bad_path", SWEEP + "    model..damping: [1, 2]\n", 12),
    ("sweep_name", SWEEP + "    name: [a, b]\n", 12),
    ("sweep_unknown_path", SWEEP + "    model.dampign: [1, 2]\n", 12),
]

WORK = [
    ("backend_quantum", _sub("dt: 0.01}", "dt: 0.01, backend: quantum}"), 9),
    ("backend_typo", _sub("dt: 0.01}", "dt: 0.01, backend: fmuu}"), 9),
    ("backend_path", _sub("dt: 0.01}", 'dt: 0.01, backend: "../../etc/passwd"}'), 9),
    ("backend_private_module", _sub("dt: 0.01}", "dt: 0.01, backend: base}"), 9),
    ("rk4_step_1e-8_over_10s", _sub("simulation: {t_end: 1, dt: 0.01}",
                                    "simulation: {t_end: 10, dt: 0.01, method: rk4, step: 1e-8}"), 9),
    ("rk4_step_1e-5_over_1000s", _sub("simulation: {t_end: 1, dt: 0.01}",
                                      "simulation: {t_end: 1000, dt: 0.001, method: rk4, step: 1e-5}"), 9),
    ("fmu_step_tiny", _sub("simulation: {t_end: 1, dt: 0.01}",
                           "simulation: {t_end: 100, dt: 0.01, backend: fmu, step: 1e-7}"), 9),
    ("output_points_1e9", _sub("dt: 0.01", "dt: 1e-9"), 9),
    ("sweep_steps_one_case",
     _sub("dt: 0.01}", "dt: 0.01, method: rk4}") + "sweep:\n  parameters:\n    simulation.step: [1e-3, 1e-10]\n", 12),
    ("grid_1e9_ranges", SWEEP + "".join(f"    {p}: {{start: 0, stop: 1, num: 1000}}\n"
                                       for p in ("model.damping", "initial.theta", "initial.omega")), 10),
    ("grid_1e10_lists", SWEEP + "".join(f"    {p}: [{', '.join(str(i / 10) for i in range(10))}]\n"
                                       for p in ("model.damping", "initial.theta", "initial.omega",
                                                 "model.gravity.mass", "model.gravity.length",
                                                 "model.torque.a", "model.torque.y", "simulation.t_end",
                                                 "simulation.dt", "model.gravity.g")), 10),
    ("grid_200k", SWEEP + "    initial.theta: {start: 0, stop: 1, num: 500}\n"
                          "    initial.omega: {start: 0, stop: 1, num: 400}\n", 10),
    ("grid_huge_product", SWEEP + "".join(f"    initial.theta{i}: [1, 2]\n" for i in range(1200)), 10),
    ("zip_unequal", SWEEP.replace("parameters:", "mode: zip\n  parameters:") +
     "    model.damping: [1, 2]\n    initial.theta: [1, 2, 3]\n", 10),
    ("range_num_over_limit", SWEEP + "    model.damping: {start: 0, stop: 1, num: 10000000}\n", 12),
]

# --- per-kind work, time limits and data files (the other kinds' sections) ------------------

_JOINT = "model:\n  inertia: 748.199 kg*mm^2\n  torque: {law: polynomial, a: 1373.4157 N*mm/rad}\n"  # lines 3-5
FORCED = "name: hostile\nkind: forced_response\n" + _JOINT + "forcing: {amplitude: 0.1, frequency: 1.5}\n"  # 6
AMPLITUDE = ("name: hostile\nkind: amplitude_sweep\n" + _JOINT +
             "frequency: 1.5\namplitudes: {start: 0, stop: 0.1, num: 20}\n")  # 6, 7
BASIN = ("name: hostile\nkind: basin_map\n" + _JOINT + "forcing: {amplitude: 0.1, frequency: 1.5}\n"
         "grid:\n  theta: {start: -1, stop: 1, num: 10}\n  omega: {start: -1, stop: 1, num: 10}\n")  # 6, 7
FREQUENCY = ("name: hostile\nkind: frequency_sweep\n" + _JOINT +
             "forcing: {amplitude: 0.1}\nfrequencies: {start: 1, stop: 2, num: 10}\n")  # 6, 7
HBM_TIME = "name: hostile\nkind: hbm_vs_time\n" + _JOINT + "forcing: {amplitude: 0.1, frequency: 1.5}\n"  # 6
BACKBONE = "name: hostile\nkind: backbone\n" + _JOINT + "amplitude: {max: 0.5}\n"  # 6
ACTUATOR = ("name: hostile\nkind: actuator_power\nactuator:\n  motor_inertia: 1e-4\n  inertia: 0.05\n"
            "  torque: {law: polynomial, a: 1.4}\n")  # actuator 3
SEA = ("name: hostile\nkind: sea_dynamics\nform: error_equation\nanalysis: frequency_response\n"
       "actuator:\n  motor_inertia: 1e-4\n  inertia: 0.05\n  torque: {law: polynomial, a: 1.4}\n"
       "motor_torque: {amplitude: 0.1}\n")  # frequency_response on line 10
DAMPING = ("name: hostile\nkind: damping_identification\ndata: {data}\n"
           "model:\n  inertia: 748.199 kg*mm^2\n  torque: {{law: polynomial, a: 6600 N*mm/rad}}\n")  # data 3

#: data files the damping_identification cases name, written beside the study files
DATA_FILES: dict[str, bytes | str] = {
    "rec_no_theta.csv": "time,angle\n0,0.001\n0.01,0.0009\n0.02,0.0008\n",
    "rec_nan.csv": "time,theta\n0,0.001\n0.01,nan\n0.02,0.0008\n",
    "rec_empty_cell.csv": "time,theta\n0,0.001\n0.01,\n0.02,0.0008\n",
    "rec_inf.csv": "time,theta\n0,0.001\n0.01,inf\n0.02,0.0008\n",
    "rec_text.csv": "time,theta\n0,0.001\n0.01,abc\n0.02,0.0008\n",
    "rec_time_back.csv": "time,theta\n0,0.001\n0.02,0.0009\n0.01,0.0008\n0.03,0.0007\n",
    "rec_time_repeat.csv": "time,theta\n0,0.001\n0.01,0.0009\n0.01,0.0008\n0.03,0.0007\n",
    "rec_two_rows.csv": "time,theta\n0,0.001\n0.01,0.0009\n",
    "rec_zero_bytes.csv": b"",
    "rec_binary.csv": bytes(range(256)) * 4,
    "rec_garbage.parquet": b"PAR1 this is not a parquet file",
    "rec_bad_unit.csv": "time [kg],theta\n0,0.001\n0.01,0.0009\n0.02,0.0008\n",
    "rec_250k_rows.csv": "time,theta\n" + "".join(f"{i},0\n" for i in range(250_000)),
}

KIND_LIMITS = [
    ("forced_transient_1e8", FORCED + "integration: {transient_periods: 100000000}\n", 7),
    ("forced_lyapunov_huge", FORCED + "integration: {lyapunov_periods: 1000000, steps_per_period: 4096}\n", 7),
    ("amplitude_settle_huge", AMPLITUDE + "integration: {settle_periods: 10000000}\n", 8),
    ("basin_grid_1000x1000", BASIN.replace("num: 10}", "num: 1000}"), 7),
    ("frequency_settle_huge", FREQUENCY + "integration: {settle_periods: 10000000}\n", 8),
    ("hbm_time_max_periods", HBM_TIME + "integration: {max_periods: 200000, steps_per_period: 8192}\n", 7),
    ("backbone_2000_x_64", BACKBONE.replace("{max: 0.5}", "{max: 0.5, num: 2000}") + "harmonics: 64\n", 6),
    ("actuator_samples", ACTUATOR + "analysis: {cycles: 100, settle_cycles: 100, samples_per_cycle: 200000}\n", 7),
    ("sea_integrate_huge", SEA + "frequency_response: {start: 1, stop: 2, integrate: true, integrate_points: 500, "
                                 "settle_periods: 100000}\n", 10),
    ("damping_250k_rows", DAMPING.format(data="rec_250k_rows.csv"), 3),
    ("time_limit_zero", GOOD + "time_limit: 0\n", 10),
    ("time_limit_negative", FORCED + "time_limit: -5\n", 7),
    ("time_limit_inf", BACKBONE + "time_limit: .inf\n", 7),
    ("time_limit_text", AMPLITUDE + "time_limit: soon\n", 8),
    ("time_limit_unit_less", BASIN + "time_limit: 1e400\n", 10),
    ("time_limit_twice", _sub("dt: 0.01}", "dt: 0.01, time_limit: 5}") + "time_limit: 5\n", None),
    ("simulation_time_limit_zero", _sub("dt: 0.01}", "dt: 0.01, time_limit: 0}"), 9),
    ("data_missing", DAMPING.format(data="no_such_record.csv"), 3),
    ("data_directory", DAMPING.format(data="."), 3),
    ("data_wrong_suffix", DAMPING.format(data="rec_nan.txt"), 3),
] + [(f"data_{name.split('.')[0]}", DAMPING.format(data=name), 3)
     for name in DATA_FILES if name != "rec_250k_rows.csv"]

CASES: list[tuple[str, bytes | str, int | None | bool]] = (
    ENCODING + EMPTY + STRUCTURE + TAGS + SIZES + NUMBERS + UNITS + KEYS + WORK + KIND_LIMITS)


def write_corpus(folder) -> dict[str, tuple]:
    """Write every case as <id>.yaml under ``folder``; returns {id: (path, line)}."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, content in DATA_FILES.items():
        (folder / name).write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
    out = {}
    for name, content, line in CASES:
        path = folder / f"{name}.yaml"
        path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
        out[name] = (path, line)
    return out
