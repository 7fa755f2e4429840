rule aircraft_models:
    input:
        KERNELS,
    output:
        nc=f"{R}/aircraft_models/aircraft_models.nc",
        png=report(
            f"{R}/figures/aircraft_models.png",
            caption="../report/aircraft_models.rst",
            category="Aircraft models",
        ),
        svg=f"{R}/figures/aircraft_models.svg",
    log:
        f"{R}/logs/aircraft_models.log",
    benchmark:
        f"{R}/benchmarks/aircraft_models.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(2000),
        runtime=attempt_scaled(30),
    params:
        *config_params("aircraft_models"),
    script:
        "../scripts/aircraft_models.py"
