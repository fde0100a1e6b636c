"""Result files: NetCDF (compressed), and the exports people open elsewhere.

* ``save_result`` writes a result as NetCDF-4 (HDF5, zlib-compressed, lossless), whole or
  not at all;
* ``export_result`` writes it as CSV (a header of names and units), MATLAB ``.mat`` (one
  variable per signal) or Parquet (units and attributes in the file's metadata);
* ``open_result`` reads any of them back as the same labelled dataset (values, units,
  long names; the attributes too except from CSV).

A signal of a result variable with a second dimension is named ``VARIABLE.LABEL`` in CSV and
Parquet (``force.Fx``) and ``VARIABLE_LABEL`` in MATLAB (``force_Fx``), whose names allow no dots.
"""

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from airshipsim.io.errors import InputError, check_input_file
from airshipsim.io.outputs import atomic_output, write_bytes
from airshipsim.sim.record import RESULT_VARIABLES, TIME_ATTRIBUTES, variable_attributes

FORMATS = ("csv", "mat", "parquet")
COMPRESSION = {"zlib": True, "complevel": 4, "shuffle": True}
LONG_NAMES = {v.name: v.long_name for v in RESULT_VARIABLES}
DECLARED = {v.name: v for v in RESULT_VARIABLES}


def save_result(ds: xr.Dataset, path, dtype: str | None = None) -> Path:
    """Write ``ds`` as zlib-compressed NetCDF-4, lossless unless ``dtype`` (``"float32"``) asks
    for a smaller precision of its floating-point variables (``netcdf_bytes``, then
    ``io.outputs.write_bytes``: whole or not at all, refused if the disk has no room)."""
    return write_bytes(path, netcdf_bytes(ds, dtype))


def netcdf_bytes(ds: xr.Dataset, dtype: str | None = None) -> memoryview:
    """``ds`` as the bytes of a compressed NetCDF-4 file (``compressed``), built in memory: HDF5
    writing to a disk that fills crashes the process (SIGSEGV), and this way no HDF5 call
    touches the disk."""
    return ds.to_netcdf(engine="h5netcdf", encoding=compressed(ds, dtype))


def compressed(ds: xr.Dataset, dtype: str | None = None) -> dict:
    """The NetCDF-4 encoding of ``save_result``: zlib on every floating-point variable."""
    precision = {"dtype": dtype} if dtype else {}
    return {name: {**COMPRESSION, **precision} for name in ds.data_vars if ds[name].dtype.kind == "f"}


def signals(ds: xr.Dataset, separator: str = ".") -> dict[str, tuple[np.ndarray, str]]:
    """``{signal name: (values over time, units)}`` of every variable with a time dimension;
    each component of a stacked variable with its own unit (``component_units``)."""
    out = {}
    for name, var in ds.data_vars.items():
        if var.dims[:1] != ("time",) or var.ndim > 2:
            continue
        if var.ndim == 1:
            out[name] = (var.values, var.attrs.get("units", ""))
            continue
        labels = var[var.dims[1]].values
        units = var.attrs.get("component_units", "").split() or [var.attrs.get("units", "")] * len(labels)
        for label, unit in zip(labels, units):
            out[f"{name}{separator}{label}"] = (var.sel({var.dims[1]: label}).values, unit)
    return out


def _attrs_json(ds: xr.Dataset) -> str:
    """The attributes as JSON (NumPy scalars and arrays as numbers and lists)."""
    return json.dumps({k: (v.tolist() if isinstance(v, (np.ndarray, np.generic)) else v) for k, v in ds.attrs.items()})


def export_result(ds: xr.Dataset, path, fmt: str) -> Path:
    """Write ``ds`` as ``fmt`` (``FORMATS``) to ``path``, whole or not at all."""
    path = Path(path)
    if fmt == "mat":
        from scipy.io import savemat

        data = {"time": ds.time.values[:, None]}
        units = {"time": "s"}
        for name, (values, unit) in signals(ds, "_").items():
            data[name], units[name] = values[:, None], unit
        data["units"], data["attributes"] = units, _attrs_json(ds)
        with atomic_output(path) as tmp:
            savemat(tmp, data, do_compression=True, long_field_names=True)
        return path
    flat = signals(ds)
    table = pd.DataFrame({n: v for n, (v, _) in flat.items()}, index=pd.Index(ds.time.values, name="time"))
    units = {"time": "s", **{n: u for n, (_, u) in flat.items()}}
    with atomic_output(path) as tmp:
        if fmt == "csv":
            with open(tmp, "w", newline="") as handle:
                handle.write("".join(f"{CSV_ATTRIBUTE}{key} = {json.dumps(value)}\n"
                                     for key, value in json.loads(_attrs_json(ds)).items()))
                table.rename(columns={c: f"{c} [{units[c]}]" for c in table.columns}).rename_axis(
                    f"time [{units['time']}]").to_csv(handle)
        elif fmt == "parquet":
            import pyarrow.parquet as pq

            pq.write_table(_arrow_table(table, units, ds), tmp, compression="zstd")
        else:
            raise InputError(f"{path}: unknown export format {fmt!r}; expected one of {', '.join(FORMATS)}")
    return path


CSV_ATTRIBUTE = "# "  # a CSV export's first lines: '# KEY = JSON value', one per attribute of the result


def _arrow_table(table: pd.DataFrame, units: dict, ds: xr.Dataset):
    """The Arrow table of an export: each field with its ``units`` in its own metadata, the time
    as the pandas index (``pandas.read_parquet`` gives it back as the index), and the units and
    attributes of the result in the schema's metadata too."""
    import pyarrow as pa

    arrow = pa.Table.from_pandas(table, preserve_index=True)
    fields = [field.with_metadata({b"units": units[field.name].encode()}) for field in arrow.schema]
    meta = {**(arrow.schema.metadata or {}), b"airshipsim.units": json.dumps(units).encode(),
            b"airshipsim.attributes": _attrs_json(ds).encode()}
    return pa.Table.from_arrays(arrow.columns, schema=pa.schema(fields, metadata=meta))


def _split(name: str, separator: str) -> tuple[str, str]:
    """``(variable, label)`` of a signal name: the longest result variable it starts with (labels
    and variable names may hold underscores: ``x_hat_u_a``)."""
    if name in LONG_NAMES:
        return name, ""
    for variable in sorted(LONG_NAMES, key=len, reverse=True):
        if name.startswith(variable + separator):
            return variable, name[len(variable) + len(separator):]
    variable, _, label = name.partition(separator)
    return variable, label


def _dataset(columns: dict[str, np.ndarray], units: dict, attrs: dict, separator: str) -> xr.Dataset:
    """The labelled dataset of flat signals (the inverse of ``signals``)."""
    time = columns.pop("time")
    grouped: dict[str, list] = {}
    for name, values in columns.items():
        variable, label = _split(name, separator)
        grouped.setdefault(variable, []).append((label, values, units.get(name, "")))
    data, coords = {}, {"time": ("time", time, dict(TIME_ATTRIBUTES))}
    for variable, parts in grouped.items():
        if variable in DECLARED:
            meta = variable_attributes(DECLARED[variable])
        else:  # a variable this version does not declare: the file's units
            units = sorted({unit for _, _, unit in parts})
            meta = {"units": units[0]} if len(units) == 1 else {"component_units": " ".join(u for _, _, u in parts)}
            meta["long_name"] = variable
        if len(parts) == 1 and parts[0][0] == "":
            data[variable] = (("time",), parts[0][1], meta)
            continue
        dim = DECLARED[variable].dims[0] if variable in DECLARED else f"{variable}_component"
        coords.setdefault(dim, [label for label, _, _ in parts])
        data[variable] = (("time", dim), np.column_stack([v for _, v, _ in parts]), meta)
    return xr.Dataset(data, coords=coords, attrs=attrs)


def open_result(path: str | os.PathLike) -> xr.Dataset:
    """A result file as the labelled dataset.

    Parameters
    ----------
    path : str or path
        A result written by ``simulate`` or ``export`` (``.nc``, ``.parquet``, ``.mat`` or ``.csv``).

    Returns
    -------
    xarray.Dataset
        The result, as ``airshipsim.simulate`` returned it (to the file's precision).
    """
    path = Path(path)
    check_input_file(path, "a result file (.nc, .parquet, .mat or .csv)")
    return _holds_a_result(_read_result(path), path)


RESULT_SIGNATURE = ("N", "E", "D")  # variables every result has (sim/record.py::RESULT_VARIABLES)


def _holds_a_result(ds: xr.Dataset, path: Path) -> xr.Dataset:
    """``ds`` if it is a result: a ``time`` coordinate, the position's variables and (but in a CSV,
    which keeps no attributes) the ``airshipsim_version`` attribute; else an ``InputError`` saying
    what the file holds instead."""
    attributes = path.suffix.lower() == ".csv" or "airshipsim_version" in ds.attrs
    if "time" in ds.coords and all(name in ds for name in RESULT_SIGNATURE) and attributes:
        return ds
    held = ", ".join(list(ds.data_vars)[:8]) or "no variables"
    raise InputError(f"{path}: not an airshipsim result (it holds {held}; a result has a time coordinate, the "
                     f"variables {', '.join(RESULT_SIGNATURE)} and the attribute airshipsim_version)")


def _csv_attributes(path: Path) -> dict:
    """The attributes a CSV export holds in its first lines (``CSV_ATTRIBUTE``)."""
    attrs = {}
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            if not line.startswith(CSV_ATTRIBUTE):
                break
            key, _, value = line[len(CSV_ATTRIBUTE):].partition(" = ")
            attrs[key] = json.loads(value)
    return attrs


def _read_result(path: Path) -> xr.Dataset:
    """The dataset in the file ``path``, by its suffix."""
    suffix = path.suffix.lower()
    try:
        if suffix == ".nc":
            return xr.load_dataset(path, engine="h5netcdf")  # results are NetCDF-4 (HDF5)
        if suffix == ".parquet":
            import pyarrow.parquet as pq

            arrow = pq.read_table(path)
            meta = arrow.schema.metadata or {}
            units = json.loads(meta.get(b"airshipsim.units", b"{}"))
            attrs = json.loads(meta.get(b"airshipsim.attributes", b"{}"))
            frame = arrow.to_pandas()
            frame = frame.reset_index() if frame.index.name == "time" else frame  # the time is the index
            return _dataset({c: frame[c].to_numpy() for c in frame.columns}, units, attrs, ".")
        if suffix == ".mat":
            from scipy.io import loadmat

            mat = loadmat(path, simplify_cells=True)
            units, attrs = mat.pop("units"), json.loads(mat.pop("attributes"))
            columns = {k: np.ravel(v).astype(float) for k, v in mat.items() if not k.startswith("__")}
            return _dataset(columns, units, attrs, "_")
        if suffix == ".csv":
            attrs = _csv_attributes(path)
            frame = pd.read_csv(path, skiprows=len(attrs))
            names = {c: c.rsplit(" [", 1)[0] for c in frame.columns}
            units = {names[c]: c.rsplit(" [", 1)[1].rstrip("]") for c in frame.columns if " [" in c}
            return _dataset({names[c]: frame[c].to_numpy() for c in frame.columns}, units, attrs, ".")
    except Exception as exc:  # noqa: BLE001 - whatever a reader raises on a file it cannot read
        reason = " ".join(str(exc).split())[:200]  # one line
        raise InputError(f"{path}: not a readable result file ({type(exc).__name__}: {reason})") from None
    raise InputError(f"{path}: unknown result file type {suffix!r}; expected .nc, .parquet, .mat or .csv")
