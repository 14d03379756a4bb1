import numpy as np, time, sys
from robotol.study.pipeline import load_study
from robotol.evaluate import montecarlo_estimate
from robotol.evaluate.analytic_yield import analytic_yield

for name, samples in [
    ("paper_two_link", 100_000),
    ("paper_rhino", 100_000),
    ("planar3_inline", 100_000),
    ("puma560_workspace", 20_000),
]:
    r = load_study(f"examples/{name}.toml")
    mc = r.study.config.estimators.montecarlo
    for response in r.responses:
        e0 = montecarlo_estimate(
            r.robot,
            r.inner,
            r.poses,
            samples=1000,
            distribution=mc.distribution,
            k=mc.k,
            response=response,
            orientation_metric=r.study.config.responses.orientation_metric,
        )
        rms = np.sqrt(np.median(e0.mean_square))
        for factor in (1.0, 2.0, 3.0):
            limit = factor * rms
            e = montecarlo_estimate(
                r.robot,
                r.inner,
                r.poses,
                samples=samples,
                distribution=mc.distribution,
                k=mc.k,
                seed=11,
                limit=limit,
                response=response,
                orientation_metric=r.study.config.responses.orientation_metric,
                confidence=0.95,
            )
            a = analytic_yield(
                r.robot,
                r.inner,
                r.poses,
                limit,
                distribution=mc.distribution,
                k=mc.k,
                response=response,
                orientation_metric=r.study.config.responses.orientation_metric,
            )
            p = e.population
            diff = a.yield_pose - p.yield_pose
            outside = np.mean((a.yield_pose < p.yield_pose_low) | (a.yield_pose > p.yield_pose_high))
            print(
                f"{name} {response} {mc.distribution} k={mc.k} limit={factor}xRMS: MC yield range [{p.yield_pose.min():.4f},{p.yield_pose.max():.4f}] max|analytic-MC|={np.abs(diff).max():.4f} outside95%={outside:.2f} n={diff.size}"
            )
