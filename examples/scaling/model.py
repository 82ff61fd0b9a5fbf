#!/usr/bin/python3
"""Scaling model of an FE² run (issue #21): wall time of the FE² footing and slope with
S-sphere DEM cells at N Gauss points on P MPI ranks.

    /usr/bin/python3 examples/scaling/model.py [--spheres 150|500|1000] [--csv FILE]
        [--png FILE] [--no-plot]

Writes docs/notes/data/2026-12-25-scaling-model.csv and docs/plots/scaling_model.png
(defaults) and prints the table and the check against the measured 1- and 2-rank runs.
Needs numpy (matplotlib for the plot). Every coefficient below is either MEASURED (the
file and date are given; docs/notes/2026-12-25-scaling-model.md has the runs) or an
ASSUMPTION (a modelled number, said so and why).

The model, per load step of a run
---------------------------------
    t_step = t_dem + t_macro + t_comm

    t_dem   = T_pp * c_trial(S) * 4 * L_max(N_c, P)          (the busiest rank's cells)
    t_macro = T_pp * a_asm * 4 * ceil(N_c / P) + n_it * t_it(n_dofs, P)     Newton
            = n_ts * a_asm * 4 * ceil(N_c / P)                               explicit
    t_comm  = (n_it * m_N  or  n_ts * m_E) * alpha * ceil(log2 P)    (allreduce latency)

    wall    = t_setup(S) + n_steps * t_step

with
    N_c = N / 4             mesh cells (Q2, 2 x 2 reduced quadrature: 4 points a cell;
                            a cell is the unit of the partition, so at most N_c ranks
                            have work)
    T_pp                    DEM trials per point per load step (Newton: iterations,
                            line-search evaluations and cut attempts; explicit: one a
                            time step), from the measured runs
    c_trial(S)              seconds of one trial at S spheres per cell:
                            Newton: KAPPA * (DEM steps per trial at S) * (CPU s per DEM
                            step at S, trial_cost), the steps per trial at 150 from the
                            footing run and their growth to S from trial_cost; KAPPA =
                            the 1 x 1 check run's measured load-step time over the
                            model's prediction without it (1.20: what a DEM step costs
                            inside FE² beyond the benchmark's CPU time);
                            explicit: the trial time measured inside the FE² slope at
                            150 spheres, times the short trials' per-step cost ratio
    L_max(N_c, P)           the busiest rank's cost in mean-cell units (imbalance below)
    a_asm                   assembly without DEM per point evaluation
    t_it(n_dofs, P)         one macro Newton iteration (continuum assembly + MUMPS):
                            a n^beta on 1 rank (fitted), / min(P, n/2e4)^gamma
    n_it, n_ts              Newton iterations / explicit time steps per load step
    n_dofs = 2 N + 4 sqrt(N)   (Q2 in 2D: 182 dofs at 72 points, 148,610 at 73,728)

Imbalance. With the cost-weighted repartitioning of the code (`Coupling/Repartition
every`, docs/fe2.md) p4est balances the summed cell weights of the previous steps to
within one cell, so the busiest rank carries
    L_max = max(w_max, (N_c / P) * (1 + drift) + grain)   for P > 1, N_c for P = 1
w_max is the costliest cell in mean-cell units (measured on the footing, derived for
the slope), `drift` the change of the cells' cost from the step that set the weights to
the step being run and `grain` the overshoot of p4est's cut in mean cells (both
measured on 2 ranks, (7), and ASSUMED to hold at every P). A plain count partition is given beside it for the
footing (`partition = count`): contiguous pieces of the cells along the space-filling
curve, the measured per-cell costs repeated to the finer mesh (ASSUMPTION: a refined
cell costs what its parent cell cost), L_max = the largest piece.
"""
import argparse
import csv
import math
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# --------------------------------------------------------------------------------------
# MEASURED inputs
# --------------------------------------------------------------------------------------
# (1) Cost of one DEM trial, benchmarks/trial_cost.cc, Dec 25, 2026, two series (04:31-04:34
# UTC in the order 150, 500, 1000 spheres; 04:45-04:52 UTC in the reverse order), load
# average 6-10 (two FE² runs of the lead and builds of other sessions beside them):
#   trial_cost examples/footing/footing_fe2.prm --spheres 150,500,1000 --scenes dry,wet
#       --methods damping --reference damping --steps 3 --iterations 4
# the footing_fe2.prm cells (Micro, Coupling: damping relaxation, tolerance 1e-3; wet:
# table bridges at 20 kPa suction) prepared to 20 kPa, 3 steps of the plane-strain path
# x 4 trials = 12 trials a row. Thread CPU time per trial (the mean of the two series,
# which differ by at most 6.6 %) and DEM steps per trial (the same in both series).
TRIAL_COST = {
    # (scene, spheres): (cpu_s_per_trial, dem_steps_per_trial)
    ("dry", 150): (12182.9e-6, 1136.3),    # series 12216.5, 12149.2 us
    ("wet", 150): (23331.9e-6, 1209.2),    # 23473.0, 23190.7
    ("dry", 500): (40051.5e-6, 1109.1),    # 39993.7, 40109.2
    ("wet", 500): (83949.4e-6, 1264.6),    # 84294.7, 83604.1
    ("dry", 1000): (102437.8e-6, 1395.8),  # 105806.0, 99069.6
    ("wet", 1000): (198068.3e-6, 1467.1),  # 196254.3, 199882.3
}

# (1b) Short trials (the explicit slope's kind), the same benchmark with --increment
# 1e-5 --steps 2 --iterations 4 (1 trial a step converged the fixed point), Dec 25,
# 04:54-04:56 UTC, load 9: CPU s per trial and DEM steps per trial.
SHORT_TRIAL_COST = {
    ("wet", 150): (7078.1e-6, 266.5),
    ("dry", 150): (1327.4e-6, 116.5),
    ("wet", 1000): (54010.7e-6, 316.5),
    ("dry", 1000): (14039.3e-6, 179.0),
}

# (2) The default footing (examples/footing/footing_fe2.prm, 72 points, 150 dry
# spheres, Newton, 6 cm): docs/notes/2026-12-17-footing-start-to-last-equilibrium.md
# (Dec 17, 2026): 36 load steps, 159 Newton iterations, 47,304 trials, 26,550,967 DEM
# steps, 178.5 s on 2 quiet ranks. Not re-run on Dec 25: at load 9-10 the run would have
# taken far more than the 5 minutes a run was allowed (the 2-step runs of (6) were made).
FOOTING = dict(
    name="footing",
    points=72,
    steps=36,
    newton_iterations=159,
    trials=47304,
    dem_steps=26550967,
    scene="dry",
    strategy="newton",
    source="docs/notes/2026-12-17-footing-start-to-last-equilibrium.md (Dec 17, 2026)",
)

# (3) The FE² slope to its collapse (examples/slope/slope_fe2.prm with the explicit
# motion-hold lines of its header, 104 wet points of 150 spheres at 100 kPa):
# docs/notes/data/2026-12-24-slope_fe2_explicit_motion_curve.csv (Dec 24, 2026), its
# 27 load steps to gravity factor 2.7: 5,864 time steps, 612,664 trials (one per point
# and time step), 11,237,988 DEM steps; the runaway step to 2.8 with runaways ending
# early (docs/notes/2026-12-24-motion-hold.md, commit 167a88a): 600 time steps, 3.0e6
# DEM steps. Imbalance on 2 ranks (count partition): 1.024 (DEM-time weighted mean).
SLOPE = dict(
    name="slope",
    points=104,
    steps=28,  # 27 to 2.7 + the runaway step
    time_steps=5864 + 600,
    trials=612664 + 600 * 104,
    dem_steps=11237988 + 3.0e6,
    scene="wet",
    strategy="explicit",
    imbalance_2_ranks=1.024,
    # DEM wall time per trial inside that run, steps 1-27: sum of dem_s_mean (369.4 s)
    # over the trials per rank (306,332); wall time at load 2.4-4.6 on the 2 cores
    # (docs/notes/2026-12-24-motion-hold.md), so an upper bound of its CPU time. These
    # short trials (18 DEM steps) took 3.4x what 18 DEM steps cost in trial_cost's long
    # trials (CPU): the load, and the fixed part of a trial (restoring the committed
    # cell, the fully measured steps with the bridge tensors).
    trial_s_150=369.4 / 306332,
    source="docs/notes/data/2026-12-24-slope_fe2_explicit_motion_curve.csv (Dec 24, 2026)",
)

# (4) Per-cell DEM cost of the footing: the `dem_steps` cell field of the 1-rank check
# run (2 load steps to 1 cm, Dec 25, 04:35 UTC; fields_0000.0.vtu read with
# examples/scaling/vtu_cells.py), DEM steps per point, the 18 cells in the rank's order.
FOOTING_CELL_STEPS = [10137.8, 9707.25, 8978, 7770, 5601.5, 4153.25, 13081.2, 13564.5,
                      13252.8, 8367, 4627, 4051.25, 10613, 14352, 17780.5, 5927.5,
                      4994.25, 4235.5]

# (5) Macro side without DEM, Dec 25, 2026 (this note).
# ASM_PER_POINT: the DEM run's assembly without its DEM time per point evaluation, the
# 1 x 1 check run (assembly_without_dem 0.0606 s over 792 point evaluations; wall time
# at load 6, so an upper bound of its CPU time).
# SOLVE_1: CPU seconds of one macro Newton iteration (assembly of continuum points +
# MUMPS analysis, factorisation and solve) against the dofs, 1 rank: the footing_fe2.prm
# mesh globally refined 2-5 times with linear elastic points, run with 1 and with 3 load
# steps (one iteration each); (CPU of 3 steps - CPU of 1 step) / 2, getrusage of the
# whole process (summary.json provenance cpu_time_s), because at load 9-10 the wall
# times were 10-25x the CPU times.
ASM_PER_POINT = 0.060576489 / 792
SOLVE_1 = [(2450, 0.0147), (9506, 0.1226), (37442, 0.6206), (148610, 3.2674)]

# (6) The check runs: footing_fe2.prm, 2 load steps to 1 cm (72 points, 150 dry
# spheres), the lead's interleaved rounds on a quiet machine (load 1.4-1.6):
# docs/notes/data/2026-12-25-threads-against-ranks.csv (mean load-step times 8.37 s on
# 1 x 1, 6.07 s on 2 x 1, 5.03 s on 1 x 2), and this session's runs of the same
# settings (the counts: trials, DEM steps, Newton iterations, per-rank DEM steps).
CHECK = [
    # ranks, threads, trials, dem_steps, newton_iterations, step imbalance (DEM steps)
    dict(ranks=1, threads=1, trials=792, dem_steps=644777, newton=8, imbalance=1.0),
    dict(ranks=2, threads=1, trials=864, dem_steps=723183, newton=9, imbalance=1.253),
    dict(ranks=1, threads=2, trials=792, dem_steps=644777, newton=8, imbalance=1.0),
]

# (7) Cost-weighted repartitioning on 2 ranks (Dec 25, 04:59-05:02 UTC, load 8-10):
# footing_fe2.prm, 4 load steps to 2 cm, Coupling/Repartition every = 1, Repartition
# weights = steps (DEM steps: deterministic), Repartition threshold = 1. curve.csv:
# weight_imbalance_before (the step's DEM steps on the partition made from the step
# before) 1.296 (step 1: the count partition), then 1.064, 1.060, 1.075; after the
# repartitioning 1.042, 1.038, 1.105, 1.075; the largest cell 0.22-0.25 of a rank's
# mean weight (2.0-2.3 mean cells). So a step runs 2-3 % above the balance its weights
# reached (DRIFT) and the balance leaves 0.35-0.95 mean cells on the busiest of 9
# (GRAIN = 0.5 with DRIFT gives 1.086 against the measured 1.060-1.075).
REPARTITION_2 = dict(before=[1.06361, 1.05961, 1.0745], after=[1.04233, 1.03816, 1.10528, 1.0745],
                     count=1.29567)

# --------------------------------------------------------------------------------------
# ASSUMPTIONS (modelled, not measured here)
# --------------------------------------------------------------------------------------
ALPHA = 5e-6  # s: latency of one allreduce hop on a cluster network (InfiniBand-class
#               MPI: 1-10 us; not measurable on this 2-core machine, whose ranks talk
#               through shared memory)
MSG_PER_NEWTON = 10  # allreduces per Newton iteration outside the solver (residual
#                      norms, convergence, line search, DEM counters)
MSG_PER_TIME_STEP = 3  # explicit: kinetic energy, motion ratio, ghost exchange
DRIFT = 0.03  # growth of the busiest rank's cost from the step that set the weights to
#               the next step: MEASURED on 2 ranks (below, (7)), applied to every P
GRAIN = 0.5  # mean cells by which p4est's cut overshoots the balanced share (the cell
#              that straddles a cut goes to the lower rank): half a mean cell, MEASURED
#              on 2 ranks as an upper estimate (7)
SOLVE_GAMMA = 0.5  # the macro iteration's time falls as P^-gamma (MUMPS in 2D strong
#                    scaling, a modest efficiency), and not past P = n_dofs / DOFS_PER_RANK;
#                    the 2-rank runs on this machine (oversubscribed, load 9) gave no
#                    usable number: 105 s of wall for a 182-dof continuum run
DOFS_PER_RANK = 2e4  # below this many dofs per rank a direct solve gains nothing more
SETUP_150 = 5.7  # s: serial start-up at 150 spheres (template packing + calibration),
#                  measured by the lead (whole run minus load steps, 14.1 - 8.4 s,
#                  threads-against-ranks.csv); scaled to S by the trial cost ratio
#                  (ASSUMPTION: its DEM steps per sphere count as a trial's do)
# Trials per point per step, Newton iterations and load steps do not change with the
# mesh, the rank count or the sphere count (ASSUMPTION: a finer mesh localises and
# may need more Newton iterations; 1,000-sphere cells are smoother).
# The footing's DEM steps per trial grow from 150 to S spheres as the benchmark's
# trials do (ASSUMPTION; steps_ratio below). The slope's explicit trials are capped
# (Coupling/Max relaxation steps = 25), so their DEM steps per trial stay as measured.


def trial_cost_per_step(scene, spheres):
    cpu, steps = TRIAL_COST[(scene, spheres)]
    return cpu / steps


def kappa():
    """Cost of a DEM step inside FE² over trial_cost's, from the 1 x 1 check run: its
    measured load-step time (quiet machine) over the model's uncorrected prediction.
    MEASURED on 1 rank, then applied to every rank count (the 2 x 1 and 1 x 2 runs
    check it)."""
    return MEASURED_STEPS_S[(1, 1)] / check_rows(kappa_=1.0)[0]["predicted"]


def footing_steps_per_trial(problem, spheres):
    base = problem["dem_steps"] / problem["trials"]
    if problem["strategy"] == "explicit":
        return base
    return base * TRIAL_COST[(problem["scene"], spheres)][1] / TRIAL_COST[(problem["scene"], 150)][1]


def short_step_ratio(scene, spheres):
    """CPU per DEM step of a short trial at `spheres` over that at 150 (measured at 150
    and 1000; 500: interpolated with the long trials' per-step ratio)."""
    if (scene, spheres) in SHORT_TRIAL_COST:
        c, n = SHORT_TRIAL_COST[(scene, spheres)]
        c0, n0 = SHORT_TRIAL_COST[(scene, 150)]
        return (c / n) / (c0 / n0)
    return trial_cost_per_step(scene, spheres) / trial_cost_per_step(scene, 150)


def c_trial(problem, spheres, lower=False):
    """Seconds of one trial of this problem at `spheres` spheres per cell.
    Newton (footing): the benchmark's CPU per DEM step x the trial's DEM steps x KAPPA
    (set from the 1 x 1 run).
    Explicit (slope): the trial cost measured inside the FE² slope at 150 spheres,
    times the short trials' per-step cost ratio S/150 (the DEM steps per trial are
    capped by Max relaxation steps and kept); lower=True gives instead the per-DEM-step
    estimate of the long trials (a lower bound: no fixed part)."""
    if problem["strategy"] == "explicit" and not lower:
        return problem["trial_s_150"] * short_step_ratio(problem["scene"], spheres)
    return KAPPA * footing_steps_per_trial(problem, spheres) * trial_cost_per_step(problem["scene"], spheres)


def cell_weights(problem):
    """Per-cell costs in mean-cell units (w_max, and the profile for a count partition)."""
    if problem["name"] == "footing":
        w = np.array(FOOTING_CELL_STEPS)
        return w / w.mean()
    return None


def w_max(problem, n_cells):
    w = cell_weights(problem)
    if w is not None:
        return float(w.max())
    # slope: per-cell spread from its 2-rank count-partition imbalance, iid cells:
    # E max of 2 sums of n cells = mean + sd/sqrt(pi) -> cv = (eta - 1) sqrt(n pi)
    n = problem["points"] / 4 / 2
    cv = (problem["imbalance_2_ranks"] - 1.0) * math.sqrt(n * math.pi)
    return 1.0 + cv * math.sqrt(2.0 * math.log(max(n_cells, 2)))


def busiest_weighted(problem, n_cells, ranks):
    if ranks == 1:
        return float(n_cells)
    wm = w_max(problem, n_cells)
    return max(wm, n_cells / ranks * (1.0 + DRIFT) + GRAIN)


def busiest_count(problem, n_cells, ranks):
    """Count partition: contiguous pieces of ceil/floor(N_c/P) cells, the measured
    per-cell profile stretched to n_cells (each measured cell's cost repeated)."""
    w = cell_weights(problem)
    if w is None or ranks == 1:
        return float(n_cells) if ranks == 1 else busiest_weighted(problem, n_cells, ranks)
    n_cells = int(round(n_cells))
    idx = np.minimum((np.arange(n_cells) * len(w)) // n_cells, len(w) - 1)
    costs = w[idx]
    bounds = np.linspace(0, n_cells, min(ranks, n_cells) + 1).round().astype(int)
    pieces = np.add.reduceat(costs, bounds[:-1]) if n_cells > 0 else np.zeros(1)
    return float(pieces.max())


def solve_time(n_dofs, ranks):
    """Macro Newton iteration (continuum assembly + direct solve): t1 = a n^beta fitted
    to the 1-rank runs (n >= 1e3 dofs), divided by min(P, n / DOFS_PER_RANK)^gamma."""
    d = np.array([x[0] for x in SOLVE_1], float)
    t = np.array([x[1] for x in SOLVE_1], float)
    big = d >= 1e3
    beta, loga = np.polyfit(np.log(d[big]), np.log(t[big]), 1)
    t1 = math.exp(loga) * n_dofs ** beta
    g = SOLVE_GAMMA
    p_eff = max(1.0, min(ranks, n_dofs / DOFS_PER_RANK))
    return t1 / p_eff ** g, beta


def n_dofs_of(points):
    # Q2, 2D: 2 dofs a node, about 4 nodes a cell (measured: 182 dofs at 18 cells, and
    # the refined meshes of the solve runs)
    return 2.0 * points + 4.0 * math.sqrt(points)


def step_time(problem, points, ranks, spheres, partition="weighted", threads=1):
    n_cells = points / 4.0
    busiest = (busiest_weighted if partition == "weighted" else busiest_count)(problem, n_cells, ranks)
    per_point_step = problem["trials"] / problem["points"] / problem["steps"]
    t_dem = per_point_step * c_trial(problem, spheres) * 4.0 * busiest / threads
    count_cells = math.ceil(n_cells / ranks)
    hops = math.ceil(math.log2(ranks)) if ranks > 1 else 0
    if problem["strategy"] == "newton":
        n_it = problem["newton_iterations"] / problem["steps"]
        t_solve = solve_time(n_dofs_of(points), ranks)[0]
        t_macro = per_point_step * ASM_PER_POINT * 4.0 * count_cells + n_it * t_solve
        t_comm = n_it * MSG_PER_NEWTON * ALPHA * hops
    else:
        n_ts = problem["time_steps"] / problem["steps"]
        t_macro = n_ts * ASM_PER_POINT * 4.0 * count_cells
        t_comm = n_ts * MSG_PER_TIME_STEP * ALPHA * hops
    used = min(ranks, math.ceil(n_cells))
    return dict(t_dem=t_dem, t_macro=t_macro, t_comm=t_comm, t_step=t_dem + t_macro + t_comm,
                busiest=busiest, imbalance=busiest / (n_cells / used), ranks_used=used)


def setup_time(problem, spheres):
    return SETUP_150 * c_trial(FOOTING, spheres) / c_trial(FOOTING, 150)


def wall(problem, points, ranks, spheres, partition="weighted"):
    s = step_time(problem, points, ranks, spheres, partition)
    return setup_time(problem, spheres) + problem["steps"] * s["t_step"], s


# --------------------------------------------------------------------------------------
# Check against the measured runs, table, CSV, plot
# --------------------------------------------------------------------------------------
MEASURED_STEPS_S = {(1, 1): 8.37, (2, 1): 6.07, (1, 2): 5.03}  # threads-against-ranks.csv


def check_rows(kappa_=None):
    """Predicted load-step time of the 2-step footing (72 points, 150 dry spheres)
    against the lead's measured means. The counts (trials, DEM steps, iterations, the
    2-rank DEM-step imbalance) are the runs' own; the model supplies the times."""
    rows = []
    per_step = trial_cost_per_step("dry", 150)
    for c in CHECK:
        busiest_share = c["imbalance"] / c["ranks"]  # of all DEM steps
        k = KAPPA if kappa_ is None else kappa_
        t_dem = k * c["dem_steps"] * per_step * busiest_share / c["threads"]
        points_rank = 72 / c["ranks"]
        t_asm = (c["trials"] / 72) * ASM_PER_POINT * points_rank
        t_solve = c["newton"] * solve_time(182, c["ranks"])[0] if SOLVE_1 else 0.0
        pred = t_dem + t_asm + t_solve
        meas = MEASURED_STEPS_S[(c["ranks"], c["threads"])]
        rows.append(dict(kappa=k, ranks=c["ranks"], threads=c["threads"], trials=c["trials"],
                         dem_steps=c["dem_steps"], newton=c["newton"],
                         imbalance=c["imbalance"], t_dem=t_dem, t_asm=t_asm,
                         t_solve=t_solve, predicted=pred, measured=meas,
                         ratio=pred / meas))
    return rows


YADE_CORE_S_PER_CELL_STEP = 4.5 * 86400 * 16 / (8192 * 100)  # issue #21: 7.6


def table(problems, points_list, ranks_list, spheres, partitions=("weighted", "count")):
    out = []
    for prob in problems:
        for part in partitions:
            if part == "count" and prob["name"] != "footing":
                continue
            for n in points_list:
                for p in ranks_list:
                    w, s = wall(prob, n, p, spheres, part)
                    cell_steps = n * prob["steps"]
                    out.append(dict(problem=prob["name"], partition=part, points=n,
                                    ranks=p, spheres=spheres, load_steps=prob["steps"],
                                    wall_s=w, wall_h=w / 3600.0, setup_s=setup_time(prob, spheres),
                                    t_step_s=s["t_step"], t_dem_s=s["t_dem"],
                                    t_macro_s=s["t_macro"], t_comm_s=s["t_comm"],
                                    imbalance=s["imbalance"], ranks_used=s["ranks_used"],
                                    core_s_per_cell_step=w * p / cell_steps,
                                    speedup=None))
    # speed-up against 1 rank
    for r in out:
        base = [x for x in out if x["problem"] == r["problem"] and x["partition"] == r["partition"]
                and x["points"] == r["points"] and x["ranks"] == 1][0]
        r["speedup"] = base["wall_s"] / r["wall_s"]
    return out


def fmt_time(s):
    if s < 120:
        return "%.0f s" % s
    if s < 7200:
        return "%.0f min" % (s / 60)
    if s < 3 * 86400:
        return "%.1f h" % (s / 3600)
    return "%.1f d" % (s / 86400)


KAPPA = 1.0  # set in main() from the 1 x 1 check run


def main():
    global KAPPA
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--csv", default=None,
                    help="default docs/notes/data/2026-12-25-scaling-model.csv (1,000 spheres; "
                         "other sizes: ..._S<n>.csv)")
    ap.add_argument("--png", default=None,
                    help="default docs/plots/scaling_model.png (other sizes: ..._S<n>.png)")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--spheres", type=int, default=1000, choices=(150, 500, 1000))
    args = ap.parse_args()
    tag = "" if args.spheres == 1000 else "_S%d" % args.spheres
    if args.csv is None:
        args.csv = os.path.join(ROOT, "docs/notes/data/2026-12-25-scaling-model%s.csv" % tag)
    if args.png is None:
        args.png = os.path.join(ROOT, "docs/plots/scaling_model%s.png" % tag)

    problems = [FOOTING, SLOPE]
    KAPPA = kappa()
    print("Measured inputs")
    for (scene, n), (cpu, st) in sorted(TRIAL_COST.items(), key=lambda x: (x[0][0], x[0][1])):
        print("  trial_cost %s %4d spheres: %6.1f ms CPU per trial, %6.0f DEM steps, %5.1f us per DEM step"
              % (scene, n, 1e3 * cpu, st, 1e6 * cpu / st))
    for prob in problems:
        tpp = prob["trials"] / prob["points"] / prob["steps"]
        print("  %s: %d load steps, %.1f trials per point per step, %.0f DEM steps per trial at 150 spheres,"
              " c_trial(150) = %.1f ms, c_trial(%d) = %.1f ms (%s)"
              % (prob["name"], prob["steps"], tpp, prob["dem_steps"] / prob["trials"],
                 1e3 * c_trial(prob, 150), args.spheres, 1e3 * c_trial(prob, args.spheres), prob["source"]))
    if SOLVE_1:
        t, beta = solve_time(2e4, 1)
        print("  macro Newton iteration (assembly + MUMPS), 1 rank: %.3g s at 2e4 dofs, %.3g s at 2e5,"
              " exponent %.2f (measured); P^-%.2f (assumed)" % (t, solve_time(2e5, 1)[0], beta, SOLVE_GAMMA))
    print("  assembly without DEM: %.0f us per point evaluation" % (1e6 * ASM_PER_POINT))
    print("  kappa (DEM step inside FE², 1 x 1 quiet run, over trial_cost's CPU): %.3f" % KAPPA)

    print("\nCheck: footing_fe2.prm, 2 load steps to 1 cm, 72 points, 150 dry spheres")
    print("  ranks x threads | trials | DEM steps | Newton | imbalance | predicted [s] | measured [s] | ratio")
    for r in check_rows(kappa_=1.0) + check_rows():
        print("  kappa %.3f: %d x %d | %d | %d | %d | %.3f | %.2f (DEM %.2f, asm %.2f, solve %.2f) | %.2f | %.2f"
              % (r["kappa"], r["ranks"], r["threads"], r["trials"], r["dem_steps"], r["newton"], r["imbalance"],
                 r["predicted"], r["t_dem"], r["t_asm"], r["t_solve"], r["measured"], r["ratio"]))

    points_list = [1000, 10000, 100000]
    ranks_list = [1, 10, 100, 1000]
    rows = table(problems, points_list, ranks_list, args.spheres)
    print("\nModel: wall time with %d-sphere cells (cost-weighted repartitioning)" % args.spheres)
    for prob in problems:
        print("  %s (%d load steps)" % (prob["name"], prob["steps"]))
        print("    points \\ ranks | " + " | ".join("%d" % p for p in ranks_list))
        for n in points_list:
            cells = [r for r in rows if r["problem"] == prob["name"] and r["partition"] == "weighted"
                     and r["points"] == n]
            print("    %6d | " % n + " | ".join(fmt_time(r["wall_s"]) for r in cells))
    print("  core-s per cell-step (one Gauss point, one load step; Yade FEMxDEM %.1f):" % YADE_CORE_S_PER_CELL_STEP)
    for prob in problems:
        for n in points_list:
            cells = [r for r in rows if r["problem"] == prob["name"] and r["partition"] == "weighted"
                     and r["points"] == n]
            print("    %s %6d: " % (prob["name"], n) + ", ".join("P=%d %.2f" % (r["ranks"], r["core_s_per_cell_step"]) for r in cells))
    for prob in problems:
        w16, _ = wall(prob, 8192, 16, args.spheres)
        w16 = setup_time(prob, args.spheres) + (w16 - setup_time(prob, args.spheres)) * 100 / prob["steps"]
        print("  Yade's size, %s: 8,192 points x 100 load steps on 16 ranks: %s (Yade: 4.5 d), %.2f core-s per cell-step"
              % (prob["name"], fmt_time(w16), w16 * 16 / (8192 * 100)))
    lo = c_trial(SLOPE, args.spheres, lower=True)
    print("  slope, trials from the long trials' cost per DEM step (no fixed part; a lower bound):"
          " c_trial(%d) = %.2f ms against %.2f ms" % (args.spheres, 1e3 * lo, 1e3 * c_trial(SLOPE, args.spheres)))
    print("  slope if its explicit time steps per load step grew as sqrt(N / 104) (the hold's dynamic"
          " relaxation crossing a finer mesh; ASSUMPTION, not measured):")
    for n in points_list:
        grown = dict(SLOPE)
        f = math.sqrt(n / SLOPE["points"])
        grown["trials"] = SLOPE["trials"] * f
        grown["time_steps"] = SLOPE["time_steps"] * f
        grown["dem_steps"] = SLOPE["dem_steps"] * f
        print("    %6d (x%.1f) | " % (n, f) + " | ".join(fmt_time(wall(grown, n, p, args.spheres)[0]) for p in ranks_list))
    print("  imbalance on 2 ranks, footing (18 cells): model weighted %.3f (measured 1.060-1.075), count %.3f"
          " (measured 1.253, 1.296)" % (busiest_weighted(FOOTING, 18, 2) / 9, busiest_count(FOOTING, 18, 2) / 9))
    print("  footing with a count partition (no repartitioning): ")
    for n in points_list:
        cells = [r for r in rows if r["problem"] == "footing" and r["partition"] == "count" and r["points"] == n]
        print("    %6d | " % n + " | ".join("%s (imbalance %.2f)" % (fmt_time(r["wall_s"]), r["imbalance"]) for r in cells))

    os.makedirs(os.path.dirname(args.csv), exist_ok=True)
    cols = ["problem", "partition", "points", "ranks", "spheres", "load_steps", "wall_s", "wall_h",
            "setup_s", "t_step_s", "t_dem_s", "t_macro_s", "t_comm_s", "imbalance", "ranks_used",
            "core_s_per_cell_step", "speedup"]
    units = ["text", "text", "-", "-", "-", "-", "s", "h", "s", "s", "s", "s", "s", "-", "-", "s", "-"]
    with open(args.csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        f.write("# units: " + ",".join(units) + "\n")
        for r in rows:
            w.writerow([("%.6g" % r[c]) if isinstance(r[c], float) else r[c] for c in cols])
        for r in check_rows(kappa_=1.0) + check_rows():
            f.write("# check %dx%d (kappa %.3f): predicted %.3f s measured %.3f s ratio %.3f\n"
                    % (r["ranks"], r["threads"], r["kappa"], r["predicted"], r["measured"], r["ratio"]))
    print("\nwrote %s" % os.path.relpath(args.csv, ROOT))

    if args.no_plot:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.6))
    ranks_fine = [1, 2, 4, 8, 10, 16, 32, 64, 100, 128, 256, 512, 1000]
    colours = {1000: "tab:blue", 10000: "tab:orange", 100000: "tab:green"}
    for prob, ls in ((FOOTING, "-"), (SLOPE, "--")):
        for n in points_list:
            t = [wall(prob, n, p, args.spheres)[0] / 3600.0 for p in ranks_fine]
            cps = [wall(prob, n, p, args.spheres)[0] * p / (n * prob["steps"]) for p in ranks_fine]
            axes[0].loglog(ranks_fine, t, ls, color=colours[n], label="%s, %g points" % (prob["name"], n))
            axes[1].loglog(ranks_fine, cps, ls, color=colours[n], label="%s, %g points" % (prob["name"], n))
    yade_wall_h = 4.5 * 24
    axes[0].loglog([16], [yade_wall_h], "k*", ms=12, label="Yade FEMxDEM: 8,192 cells x 100 steps, 16 cores")
    for prob, mk in ((FOOTING, "o"), (SLOPE, "s")):
        w16 = wall(prob, 8192, 16, args.spheres)[0]
        w16 = setup_time(prob, args.spheres) + (w16 - setup_time(prob, args.spheres)) * 100 / prob["steps"]
        axes[0].loglog([16], [w16 / 3600.0], mk, mfc="none", color="k",
                       label="this model, %s at Yade's size (8,192 points x 100 steps)" % prob["name"])
    axes[1].axhline(YADE_CORE_S_PER_CELL_STEP, color="k", lw=1, ls=":")
    axes[1].loglog([16], [YADE_CORE_S_PER_CELL_STEP], "k*", ms=12, label="Yade FEMxDEM (%.1f core-s)" % YADE_CORE_S_PER_CELL_STEP)
    axes[0].set_xlabel("MPI ranks (1 core each)")
    axes[0].set_ylabel("modelled wall time of the run [h]")
    axes[0].set_title("%d-sphere cells: wall time" % args.spheres)
    axes[1].set_xlabel("MPI ranks (1 core each)")
    axes[1].set_ylabel("core-s per cell-step (point x load step)")
    axes[1].set_title("cost per cell-step (footing: Newton, slope: explicit)")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    axes[1].legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.png), exist_ok=True)
    fig.savefig(args.png, dpi=110)
    print("wrote %s" % os.path.relpath(args.png, ROOT))


if __name__ == "__main__":
    main()
