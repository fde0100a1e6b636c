"""Result files: compressed NetCDF, CSV, MATLAB and Parquet exports, read back as the same dataset."""

import numpy as np
import pytest
import xarray as xr

import airshipsim
from airshipsim.cli import main
from airshipsim.io.errors import InputError
from airshipsim.sim.files import export_result, open_result, save_result


@pytest.fixture(scope="module")
def result():
    return airshipsim.simulate("positioning-actual", simulation__duration=20.0)


def test_netcdf_is_compressed_and_float64_is_lossless(result, tmp_path):
    plain = tmp_path / "plain.nc"
    result.to_netcdf(plain, engine="scipy")
    lossless = save_result(result, tmp_path / "run64.nc")
    xr.testing.assert_identical(open_result(lossless), result)
    small = save_result(result, tmp_path / "run32.nc", dtype="float32")
    assert small.stat().st_size < 0.5 * plain.stat().st_size  # 0.45 of it on 2026-12-24
    back = open_result(small)
    for name, var in result.data_vars.items():
        np.testing.assert_array_equal(back[name].values, var.values.astype(np.float32), err_msg=name)
    np.testing.assert_array_equal(back.time.values, result.time.values)  # the coordinate stays float64


@pytest.mark.parametrize("fmt", ["parquet", "mat", "csv"])
def test_an_export_reads_back_as_the_same_values_and_units(result, tmp_path, fmt):
    path = export_result(result, tmp_path / f"run.{fmt}", fmt)
    back = open_result(path)
    for name, var in result.data_vars.items():
        assert name in back, name
        np.testing.assert_array_equal(back[name].values, var.values, err_msg=name)
        assert back[name].attrs == var.attrs, name  # units (or each component's), long and standard names
        assert back[name].dims == var.dims, name
    np.testing.assert_array_equal(back.time.values, result.time.values)
    assert back.attrs["scenario"] == result.attrs["scenario"]  # the run's attributes, CSV's in its first lines
    assert back.attrs["wrench_limits"] == list(result.attrs["wrench_limits"])
    assert back.attrs["controller"] == "bsmc" and back.attrs["seed"] == result.attrs["seed"]


def test_the_csv_header_names_each_signal_with_its_own_unit(result, tmp_path):
    lines = export_result(result, tmp_path / "run.csv", "csv").read_text().splitlines()
    attributes = [line for line in lines if line.startswith("# ")]
    assert '# controller = "bsmc"' in attributes and '# scenario_name = "positioning-actual"' in attributes
    header = lines[len(attributes)].split(",")
    assert header[0] == "time [s]" and "N [m]" in header and "force.Fx [N]" in header and "force.Mz [N.m]" in header
    assert "x_hat.u_a [m/s]" in header and "x_hat.r [rad/s]" in header and "eta_hat.q0 [1]" in header
    import pandas as pd

    assert len(pd.read_csv(tmp_path / "run.csv", comment="#")) == result.sizes["time"]  # as pandas reads it


def test_parquet_gives_each_field_its_unit_and_the_time_as_index(result, tmp_path):
    import pandas as pd
    import pyarrow.parquet as pq

    path = export_result(result, tmp_path / "run.parquet", "parquet")
    schema = pq.read_schema(path)
    assert schema.field("force.Fx").metadata == {b"units": b"N"}
    assert schema.field("force.Mz").metadata == {b"units": b"N.m"}
    assert schema.field("time").metadata == {b"units": b"s"}
    frame = pd.read_parquet(path)
    assert frame.index.name == "time" and np.array_equal(frame.index.to_numpy(), result.time.values)


UDUNITS_SYMBOLS = {"m", "s", "rad", "N", "1"}  # the UDUNITS-2 symbols the results use (SI, and 1 for a ratio)


def _udunits_product(unit: str) -> bool:
    """Whether ``unit`` is a UDUNITS-2 product of known symbols with integer powers: ``N m``,
    ``N.m``, ``m/s``, ``m2/s2``, ``1/s`` (not prose such as ``N or N m``)."""
    import re

    factors = [f for part in unit.split("/") for f in re.split(r"[ .]", part)]
    symbol = re.compile(r"([A-Za-z]+)(-?\d+)?")  # a symbol and its power: m2, s-1
    return bool(factors) and all(f == "1" or (symbol.fullmatch(f) and symbol.fullmatch(f)[1] in UDUNITS_SYMBOLS)
                                 for f in factors)


def test_every_unit_is_a_udunits_string_and_the_file_says_cf(result):
    from airshipsim.sim.record import RESULT_VARIABLES

    units = {u for v in RESULT_VARIABLES for u in v.component_units()}
    assert units and all(_udunits_product(u) for u in units), sorted(units)
    assert not _udunits_product("N or N m")  # the check can fail
    assert result.attrs["Conventions"].startswith("CF-")
    assert result.psi.attrs["standard_name"] == "platform_yaw" and result.time.attrs["axis"] == "T"
    for name, var in result.data_vars.items():
        if "component_units" in var.attrs:  # stacked quantities: one unit each, along the second dimension
            assert len(var.attrs["component_units"].split()) == var.sizes[var.dims[1]] and "units" not in var.attrs, name
        else:
            assert _udunits_product(var.attrs["units"]), name
    assert result.force.attrs["component_units"] == "N N N N.m N.m N.m" and result.wind.attrs["units"] == "m/s"


def test_the_mat_file_has_one_variable_per_signal(result, tmp_path):
    from scipy.io import loadmat

    mat = loadmat(export_result(result, tmp_path / "run.mat", "mat"), simplify_cells=True)
    assert mat["force_Fx"].shape == (result.sizes["time"],)
    assert mat["units"]["force_Fx"] == "N" and mat["units"]["force_Mz"] == "N.m" and "x_hat_u_a" in mat


def test_simulate_writes_float32_unless_asked_and_export_reads_it(tmp_path, capsys):
    out = tmp_path / "run.nc"
    args = ["simulate", "positioning-actual", "--set", "simulation.duration=2", "--out", str(out)]
    assert main(args) == 0
    assert xr.open_dataset(out).N.encoding["dtype"] == np.float32
    assert main([*args, "--precision", "float64"]) == 0
    assert xr.open_dataset(out).N.encoding["dtype"] == np.float64


def test_the_export_command(result, tmp_path, capsys):
    nc = save_result(result, tmp_path / "run.nc")
    assert main(["export", str(nc), "--format", "parquet"]) == 0
    assert (tmp_path / "run.parquet").exists()
    assert main(["export", str(tmp_path / "missing.nc"), "--format", "csv"]) == 2
    assert "file not found" in capsys.readouterr().err


def test_a_file_that_is_no_result_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.nc"
    bad.write_text("not netcdf")
    with pytest.raises(InputError, match="bad.nc"):
        open_result(bad)
