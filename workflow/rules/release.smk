rule release_limit:
    input:
        KERNELS,
    output:
        nc=f"{R}/release/release_limit.nc",
        png=report(
            f"{R}/figures/release_limit.png",
            caption="../report/release_limit.rst",
            category="Release limit",
        ),
        svg=f"{R}/figures/release_limit.svg",
    log:
        f"{R}/logs/release_limit.log",
    benchmark:
        f"{R}/benchmarks/release_limit.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(2000),
        runtime=attempt_scaled(60),
    params:
        *config_params("release_limit"),
    script:
        "../scripts/release_limit.py"


rule temperature:
    input:
        KERNELS,
    output:
        nc=f"{R}/temperature/temperature.nc",
        csv=f"{R}/tables/temperature.csv",
        png=report(
            f"{R}/figures/temperature.png",
            caption="../report/temperature.rst",
            category="Temperature",
        ),
        svg=f"{R}/figures/temperature.svg",
    log:
        f"{R}/logs/temperature.log",
    benchmark:
        f"{R}/benchmarks/temperature.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(30),
    params:
        *config_params("temperature"),
    script:
        "../scripts/temperature.py"
