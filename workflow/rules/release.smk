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


rule free_pitch:
    input:
        KERNELS,
    output:
        nc=f"{R}/free_pitch/free_pitch.nc",
        csv=f"{R}/tables/free_pitch.csv",
        png=report(
            f"{R}/figures/free_pitch.png",
            caption="../report/free_pitch.rst",
            category="Free pitch",
        ),
        svg=f"{R}/figures/free_pitch.svg",
    log:
        f"{R}/logs/free_pitch.log",
    benchmark:
        f"{R}/benchmarks/free_pitch.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(30),
    params:
        *config_params("free_pitch"),
    script:
        "../scripts/free_pitch.py"
