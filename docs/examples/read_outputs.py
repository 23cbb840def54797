#!/usr/bin/python3
"""Reading a run's outputs elsewhere: column.csv with pandas, run.nc with xarray.

    segcrush run cases/thesis/parity_tri.yaml --set output.format=both --out out/tri
    /usr/bin/python3 docs/examples/read_outputs.py out/tri S

Prints the species' fraction at the base and the top at the last output from
both files (they hold the same numbers), and draws its terminal profile from
run.nc into DIR/profile_SPECIES.png. Debian: python3-pandas, python3-xarray,
python3-netcdf4, python3-matplotlib (scripts/install-deps installs them).
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd
import xarray as xr

run = sys.argv[1]
# column.csv: one row per (t, z), one column per species name
col = pd.read_csv(f"{run}/column.csv")
species = sys.argv[2] if len(sys.argv) > 2 else col.columns[2]
last = col[col.t == col.t.max()]
print(f"column.csv: {species} at t = {last.t.iloc[0]:g}: base {last[species].iloc[0]:.6f}, top {last[species].iloc[-1]:.6f}")

# run.nc: phi(time, species, z); the species coordinate holds the names and species_size the diameters
ds = xr.open_dataset(f"{run}/run.nc")
prof = ds.phi.sel(species=species).isel(time=-1)
size = float(ds.species_size.sel(species=species))
print(f"run.nc:     {species} at t = {float(prof.time):g}: base {float(prof[0]):.6f}, top {float(prof[-1]):.6f} (d = {size:g})")

fig, ax = plt.subplots(figsize=(4.5, 4.5))
ax.plot(prof, ds.z, "o-", color="#0072B2", label=f"t = {float(prof.time):g}")
ax.plot(ds.phi.sel(species=species).isel(time=0), ds.z, "s--", color="#D55E00", label="t = 0")
ax.set_xlabel(f"phi of {species} (d = {size:g})")
ax.set_ylabel("z")
ax.set_title(f"{ds.attrs['title']}: {species}, from run.nc")
ax.legend(loc="best")
fig.tight_layout()
fig.savefig(f"{run}/profile_{species}.png", dpi=90)
print(f"wrote {run}/profile_{species}.png")
