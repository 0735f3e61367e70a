"""The fuzz tier's fixed corpus: the inputs that found the defects of the reliability
issue (docs/stability.md, "Files and processes" and "Representable scales"), each run
before the generated cases. A case is (kind, name, what): the kinds are those of
fuzz.py (dem_set, fe_set, dem_text, fe_text, flags, h5)."""

# --set overrides of the small DEM scene.
DEM_SETS = [
    ["Loading/Plate mass=1e308"],
    ["Loading/Plate mass=1e90"],
    ["Material/Density=1e308"],
    ["Loading/Pressure=1e308"],
    ["Loading/Shear velocity=1e308"],
    ["Cell/Cell length=1e308"],
    ["Material/Normal stiffness=1e308"],
    ["Material/Density=1e-320"],
    ["Integration/Time step=1e-320"],
    ["Cell/Number of disks=100000000"],
    ["Loading/Pressure=0.05"],
    ["Integration/Time step=1.24"],
    ["Material/Normal damping=1e5", "Material/Tangential damping=1e5"],
    ["Loading/Plate mass=1e-6"],
    ["Cell/Initial solid fraction=0.01"],
    ["Cell/Number of disks=1"],
    ["Protocol/Shear strain=1e100"],
    ["Output/Samples per unit strain=1e100"],
]

# --set overrides of the small FE scene.
FE_SETS = [
    ["Loading/Normal pressure=1e308"],
    ["Loading/Top velocity=0"],
    ["Plasticity/Dilatancy angle=1e-320"],
    ["Material/Shear modulus=1e308"],
    ["Material/Shear modulus=1e-320"],
    ["Material/Internal length=1e-320"],
    ["Material/Poisson ratio=0.5"],
    ["Material/Coupling modulus=0"],
    ["Loading/Load steps=0"],
    ["Loading/Final top displacement=1e308"],
]

# Command lines: {run}, {fields}, {fe}, {scene}, {fe_scene}, {out} are filled in.
FLAGS = [
    ["cg", "{run}", "--y-range", "-1e308:1e308", "--output", "{out}"],
    ["cg", "{run}", "--width", "1e308", "--output", "{out}"],
    ["cg", "{run}", "--bootstrap", "1", "--output", "{out}"],
    ["cg", "{run}", "--grid", "4096x4096", "--output", "{out}"],
    ["cg", "{run}", "--window", "5:2", "--output", "{out}"],
    ["cg", "{run}", "--profile-bins", "100001", "--output", "{out}"],
    ["dem", "{scene}", "--set", "Material/Density=1\nsubsection Cell", "--output", "{out}"],
    ["dem", "{scene}", "--threads", "0", "--output", "{out}"],
    ["dem", "{scene}", "--stop-after-steps", "-1", "--output", "{out}"],
    ["compare", "{fe}", "{fields}", "--replicates", "1", "--output", "{out}"],
    ["compare", "{fe}", "{fields}", "--gap-tolerance", "nan", "--output", "{out}"],
    ["fe", "{fe_scene}", "--set", "Loading/Load steps=-1", "--output", "{out}"],
]

# Scene texts (the small scene's text is {base}; {self} is the file's own path).
DEM_TEXTS = [
    "include {self}\n",
    "include /dev/zero\n",
    "",
    "{base}\nsubsection Cell\n  set Number of disks = 12abc\nend\n",
    "{base}\nsubsection Cell\n",
]

# HDF5 corruptions: (file, path, action, value), see fuzz.py corrupt().
H5 = [
    ("checkpoint.h5", "cell/particles@free_count", "set_attribute", -5),
    ("checkpoint.h5", "cell/particles@bottom_count", "set_attribute", 10**9),
    ("checkpoint.h5", "protocol@stage", "set_attribute", 99),
    ("checkpoint.h5", "protocol@sample_interval", "set_attribute", 0),
    ("checkpoint.h5", "cell/totals@steps", "set_attribute", -100),
    ("checkpoint.h5", "cell/particles/x", "nan", None),
    ("checkpoint.h5", "cell/list/partner", "set_value", 10**9),
    ("checkpoint.h5", "cell/list/offsets", "truncate", None),
    ("run.h5", "snapshots/000000/particles/position", "nan", None),
    ("run.h5", "snapshots/000000/particles/position", "transpose", None),
    ("run.h5", "snapshots/000000/contacts/pair", "set_value", 10**9),
    ("run.h5", "@format", "set_attribute", "gouge-cg-fields 1"),
    ("fields.h5", "@format", "set_attribute", "gouge-dem-run 1"),
    ("fields.h5", "profile/y", "nan", None),
    ("fe.h5", "@format", "set_attribute", "gouge-dem-run 1"),
    ("fe.h5", "load_steps/time", "truncate", None),
]
