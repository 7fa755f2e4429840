rule calibrate:
    input:
        KERNELS,
    output:
        nc="results/calibration/calibration.nc",
        json=report(
            "results/calibration/calibration.json",
            caption="../report/calibration.rst",
            category="Calibration",
        ),
        png=report(
            "results/calibration/calibration.png",
            caption="../report/calibration.rst",
            category="Calibration",
        ),
    log:
        "results/logs/calibrate.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(15),
    params:
        config=study_config(),
    script:
        "../scripts/calibrate.py"
