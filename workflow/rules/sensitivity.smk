rule sensitivity_sample:
    output:
        "results/sensitivity/samples/{design}-{kind}.nc",
    log:
        "results/logs/sensitivity/sample-{design}-{kind}.log",
    wildcard_constraints:
        kind="sobol|pce",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
    script:
        "../scripts/sensitivity_sample.py"


rule sensitivity_evaluate:
    input:
        "results/sensitivity/samples/{design}-{kind}.nc",
        KERNELS,
    output:
        "results/sensitivity/evaluations/{design}-{kind}/chunk-{scatteritem}.nc",
    log:
        "results/logs/sensitivity/evaluate-{design}-{kind}-{scatteritem}.log",
    wildcard_constraints:
        kind="sobol|pce",
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(2000),
        runtime=attempt_scaled(30),
    params:
        config=study_config(),
    script:
        "../scripts/sensitivity_evaluate.py"


rule sensitivity_gather:
    input:
        chunks=gather.sensitivity(
            "results/sensitivity/evaluations/{{design}}-{{kind}}/chunk-{scatteritem}.nc"
        ),
        samples="results/sensitivity/samples/{design}-{kind}.nc",
    output:
        "results/sensitivity/evaluations/{design}-{kind}.nc",
    log:
        "results/logs/sensitivity/gather-{design}-{kind}.log",
    wildcard_constraints:
        kind="sobol|pce",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/gather.py"


rule sobol:
    input:
        unpack(sensitivity_inputs("sobol")),
    output:
        report(
            "results/sensitivity/sobol.nc",
            caption="../report/sobol.rst",
            category="Sensitivity",
        ),
    log:
        "results/logs/sensitivity/sobol.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
        designs=SENS_DESIGNS_EXPANDED,
    script:
        "../scripts/sensitivity_indices.py"


rule pce:
    input:
        unpack(sensitivity_inputs("pce")),
    output:
        report(
            "results/sensitivity/pce.nc",
            caption="../report/pce.rst",
            category="Sensitivity",
        ),
    log:
        "results/logs/sensitivity/pce.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
        designs=SENS_DESIGNS_EXPANDED,
    script:
        "../scripts/sensitivity_indices.py"


rule sensitivity_figure:
    input:
        "results/sensitivity/sobol.nc",
    output:
        png=report(
            "results/figures/sobol_indices.png",
            caption="../report/sobol_figure.rst",
            category="Sensitivity",
        ),
        svg="results/figures/sobol_indices.svg",
    log:
        "results/logs/sensitivity/figure.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/sensitivity_figure.py"


rule sensitivity_summary:
    input:
        sobol="results/sensitivity/sobol.nc",
        pce="results/sensitivity/pce.nc",
    output:
        "results/sensitivity/summary.md",
    log:
        "results/logs/sensitivity/summary.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
    script:
        "../scripts/sensitivity_summary.py"
