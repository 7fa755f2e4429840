rule calibrate:
    input:
        KERNELS,
    output:
        nc=f"{R}/calibration/calibration.nc",
        json=report(
            f"{R}/calibration/calibration.json",
            caption="../report/calibration.rst",
            category="Calibration",
        ),
        png=report(
            f"{R}/calibration/calibration.png",
            caption="../report/calibration.rst",
            category="Calibration",
        ),
    log:
        f"{R}/logs/calibrate.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(15),
    params:
        *config_params("calibrate"),
    script:
        "../scripts/calibrate.py"
