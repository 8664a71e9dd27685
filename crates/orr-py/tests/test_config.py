"""config.rs: orr.RecognizerConfig."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import orr


def test_the_default_is_the_recommended_preset_and_the_shipped_file() -> None:
    c = orr.RecognizerConfig()
    assert c == orr.RecognizerConfig.recommended() != orr.RecognizerConfig.paper()
    assert orr.Recognizer().config == c
    path = Path(__file__).resolve().parents[3] / "configs" / "recommended.toml"
    assert orr.RecognizerConfig.from_toml(path) == c


def test_paper_preset() -> None:
    c = orr.RecognizerConfig.paper()
    assert c.dt == 0.1
    assert c.modalities == ["gaze", "pointing"]
    assert (c.width_m, c.depth_m, c.cell_size_m) == (2.0, 1.0, 0.05)
    assert c.n_consecutive == 3
    assert c.field_params == orr.FieldParams.paper()
    assert c.max_persons >= 1 and c.cue_timeout > 0
    # The paper holds a cue until its timeout; the default drives the field with it for 0.1 s.
    assert c.cue_hold == c.cue_timeout == 1.0
    assert orr.RecognizerConfig().cue_hold == 0.1
    assert orr.RecognizerConfig().with_settings({"cue_hold_secs": 0.3}).cue_hold == 0.3
    with pytest.raises(orr.ConfigError, match="cue_hold_secs"):
        orr.RecognizerConfig().with_settings({"cue_hold_secs": -1.0})


def test_toml_round_trips() -> None:
    c = orr.RecognizerConfig.paper()
    text = c.to_toml()
    assert "[recognizer]" in text
    assert orr.RecognizerConfig.from_toml_str(text) == c


def test_missing_recognizer_table_is_the_default_and_other_tables_are_ignored() -> None:
    assert orr.RecognizerConfig.from_toml_str('[daemon]\nanything = "goes"\n') == orr.RecognizerConfig()


def test_values_override_the_preset() -> None:
    c = orr.RecognizerConfig.from_toml_str("[recognizer]\ndt_secs = 0.05\nmax_persons = 2\n")
    assert (c.dt, c.max_persons) == (0.05, 2)
    assert c != orr.RecognizerConfig()


def test_unknown_key_is_a_config_error_naming_it() -> None:
    with pytest.raises(orr.ConfigError, match="bogus"):
        orr.RecognizerConfig.from_toml_str("[recognizer]\nbogus = 1\n")


def test_invalid_value_names_the_key_and_rule() -> None:
    with pytest.raises(orr.ConfigError, match=r"^recognizer\.dt_secs must be finite and > 0 s, got -1$"):
        orr.RecognizerConfig.from_toml_str("[recognizer]\ndt_secs = -1.0\n")


def test_from_toml_reads_a_file(tmp_path: Path) -> None:
    path = tmp_path / "orr.toml"
    path.write_text("[recognizer]\ndt_secs = 0.2\n")
    assert orr.RecognizerConfig.from_toml(path).dt == 0.2
    assert orr.RecognizerConfig.from_toml(str(path)).dt == 0.2
    assert orr.Recognizer.from_toml(path).config.dt == 0.2


def test_a_missing_file_is_file_not_found(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        orr.RecognizerConfig.from_toml(tmp_path / "absent.toml")


def test_repr_mentions_the_modalities() -> None:
    assert "modalities=[\"gaze\", \"pointing\"]" in repr(orr.RecognizerConfig.paper())


def test_the_shipped_paper_config_is_the_paper_preset() -> None:
    path = Path(__file__).resolve().parents[3] / "configs" / "paper.toml"
    if not path.is_file():
        pytest.skip(f"{path} is not in this checkout")
    assert orr.RecognizerConfig.from_toml(path) == orr.RecognizerConfig.paper()
    assert orr.Recognizer.from_toml(path).config == orr.RecognizerConfig.paper()


def test_with_settings_changes_the_named_keys_and_nothing_else() -> None:
    base = orr.RecognizerConfig()
    c = base.with_settings(
        {
            "field.h": -0.5,
            "field.tau_secs": 1,  # an int sets a float key
            "cues_per_tick": "latest",
            "modalities[0].variance_m2": 0.03,
            "rest_target_m": [1.0, 1.2, 0.5],
            "kernel.sigma": {"cells": 1.0},
        }
    )
    assert (c.field_params.h, c.field_params.tau) == (-0.5, 1.0)
    assert (base.cues_per_tick, c.cues_per_tick) == ("all", "latest")
    assert orr.RecognizerConfig.paper().cues_per_tick == "latest"
    # The same as the shipped file with those keys edited.
    path = Path(__file__).resolve().parents[3] / "configs" / "recommended.toml"
    text = path.read_text()
    for old, new in [
        ("h = -0.38 ", "h = -0.5 "),
        ("tau_secs = 0.26 ", "tau_secs = 1.0 "),
        ('cues_per_tick = "all"', 'cues_per_tick = "latest"'),
        ("variance_m2 = 0.06            # CHANGED (Table I 0.03", "variance_m2 = 0.03            # (Table I 0.03"),
        ("rest_target_m = [1.0, 1.25, 0.4]", "rest_target_m = [1.0, 1.2, 0.5]"),
        ("sigma = { cells = 0.7 }", "sigma = { cells = 1.0 }"),
    ]:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    assert orr.RecognizerConfig.from_toml_str(text) == c
    # Everything not named is the base's: setting the keys back gives the base again.
    assert c.with_settings(
        {
            "field.h": -0.38,
            "field.tau_secs": 0.26,
            "cues_per_tick": "all",
            "modalities[0].variance_m2": 0.06,
            "rest_target_m": [1.0, 1.25, 0.4],
            "kernel.sigma": {"cells": 0.7},
        }
    ) == base
    assert base.with_settings({}) == base
    # NumPy scalars are numbers too.
    assert base.with_settings({"field.h": np.float32(-0.5), "max_persons": np.int64(3)}) == base.with_settings(
        {"field.h": -0.5, "max_persons": 3}
    )


def test_with_settings_names_a_bad_key_a_bad_type_and_a_broken_rule() -> None:
    c = orr.RecognizerConfig()
    with pytest.raises(orr.ConfigError, match=r"recognizer\.field\.bogus is not a key"):
        c.with_settings({"field.bogus": 1.0})
    with pytest.raises(orr.ConfigError, match="h"):
        c.with_settings({"field.h": "low"})
    with pytest.raises(orr.ConfigError, match=r"^recognizer\.dt_secs must be finite and > 0 s, got -1$"):
        c.with_settings({"dt_secs": -1.0})
    with pytest.raises(TypeError, match=r"field\.h: a value of type NoneType has no TOML form"):
        c.with_settings({"field.h": None})  # type: ignore[dict-item]


def test_the_accurate_preset_file_names_only_what_it_changes() -> None:
    path = Path(__file__).resolve().parents[3] / "configs" / "accurate.toml"
    accurate = orr.RecognizerConfig.from_toml(path)
    keys = {"field.tau_secs": 0.25, "field.h": -0.42, "attention.semi_saturation": 0.03}
    assert accurate == orr.RecognizerConfig().with_settings(keys) != orr.RecognizerConfig()
    # A nested table given in part keeps the default's other keys (not the paper's).
    partial = orr.RecognizerConfig.from_toml_str("[recognizer.field]\nh = -0.5\n")
    assert partial == orr.RecognizerConfig().with_settings({"field.h": -0.5})
    assert partial.field_params.c_mem == orr.RecognizerConfig().field_params.c_mem != orr.RecognizerConfig.paper().field_params.c_mem
