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
    assert small.stat().st_size < 0.45 * plain.stat().st_size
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
        assert back[name].attrs["units"] == var.attrs["units"], name
        assert back[name].dims == var.dims, name
    np.testing.assert_array_equal(back.time.values, result.time.values)
    if fmt != "csv":  # CSV has no place for the attributes
        assert back.attrs["scenario"] == result.attrs["scenario"]
        assert back.attrs["wrench_limits"] == list(result.attrs["wrench_limits"])


def test_the_csv_header_names_each_signal_with_its_unit(result, tmp_path):
    header = export_result(result, tmp_path / "run.csv", "csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time [s]" and "N [m]" in header and "force.Fx [N or N m]" in header
    assert "x_hat.u_a [m/s or rad/s]" in header


def test_the_mat_file_has_one_variable_per_signal(result, tmp_path):
    from scipy.io import loadmat

    mat = loadmat(export_result(result, tmp_path / "run.mat", "mat"), simplify_cells=True)
    assert mat["force_Fx"].shape == (result.sizes["time"],)
    assert mat["units"]["force_Fx"] == "N or N m" and "x_hat_u_a" in mat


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
