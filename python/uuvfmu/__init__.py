"""Python hosts for the uuv_plant / uuv_controller Co-Simulation FMUs (FMI 2.0 and FMI 3.0).

Modules:
  fmus      where the FMUs and the campaign's worker program are found (one lookup rule:
            --fmu-dir, $UUV_FMU_DIR / $UUV_CAMPAIGN_WORKER, the current directory's checkout)
  names     variable-name resolution from each FMU's modelDescription.xml (one place for naming)
  wiring    the closed loops' connections by name (two FMUs, or three with the thrusters)
  master    the Gauss-Seidel fmpy master of docs/ARCHITECTURE.md (FMU2Slave or FMU3Slave, by
            each FMU's fmiVersion) and the metrics
  cosim     the same closed loops through OSP libcosim (libcosimpy), loaded from an SSP
  ssp       writing the closed-loop SSP (SystemStructure.ssd + resources/*.fmu)
  container writing the closed-loop FMU container with fmpy.container_fmu
  results   CSV writing/reading, figures
"""
import os

# What the functions take as a file or folder: a str or any path-like (pathlib.Path, ...).
PathArg = str | os.PathLike[str]

AXES = ("surge", "sway", "heave", "pitch", "yaw")
N_AXES = 5
