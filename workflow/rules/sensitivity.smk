rule sensitivity_sample:
    output:
        f"{R}/sensitivity/samples/{{design}}-{{kind}}.nc",
    log:
        f"{R}/logs/sensitivity/sample-{{design}}-{{kind}}.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/sample-{{design}}-{{kind}}.tsv"
    wildcard_constraints:
        kind="sobol|pce",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("sensitivity_sample"),
    script:
        "../scripts/sensitivity_sample.py"


rule sensitivity_evaluate:
    input:
        f"{R}/sensitivity/samples/{{design}}-{{kind}}.nc",
        KERNELS,
    output:
        f"{R}/sensitivity/evaluations/{{design}}-{{kind}}/chunk-{{scatteritem}}.nc",
    log:
        f"{R}/logs/sensitivity/evaluate-{{design}}-{{kind}}-{{scatteritem}}.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/evaluate-{{design}}-{{kind}}-{{scatteritem}}.tsv"
    wildcard_constraints:
        kind="sobol|pce",
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(2000),
        runtime=attempt_scaled(30),
    params:
        *config_params("sensitivity_evaluate"),
    script:
        "../scripts/sensitivity_evaluate.py"


rule sensitivity_gather:
    input:
        chunks=gather.sensitivity(
            f"{R}/sensitivity/evaluations/{{{{design}}}}-{{{{kind}}}}/chunk-{{scatteritem}}.nc"
        ),
        samples=f"{R}/sensitivity/samples/{{design}}-{{kind}}.nc",
    output:
        f"{R}/sensitivity/evaluations/{{design}}-{{kind}}.nc",
    log:
        f"{R}/logs/sensitivity/gather-{{design}}-{{kind}}.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/gather-{{design}}-{{kind}}.tsv"
    wildcard_constraints:
        kind="sobol|pce",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/sensitivity_gather.py"


rule sobol:
    input:
        unpack(sensitivity_inputs("sobol")),
    output:
        report(
            f"{R}/sensitivity/sobol.nc",
            caption="../report/sobol.rst",
            category="Sensitivity",
        ),
    log:
        f"{R}/logs/sensitivity/sobol.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/sobol.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("sobol"),
    script:
        "../scripts/sensitivity_indices.py"


rule pce:
    input:
        unpack(sensitivity_inputs("pce")),
    output:
        report(
            f"{R}/sensitivity/pce.nc",
            caption="../report/pce.rst",
            category="Sensitivity",
        ),
    log:
        f"{R}/logs/sensitivity/pce.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/pce.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("pce"),
    script:
        "../scripts/sensitivity_indices.py"


rule sensitivity_figure:
    input:
        f"{R}/sensitivity/sobol.nc",
    output:
        png=report(
            f"{R}/figures/sobol_indices.png",
            caption="../report/sobol_figure.rst",
            category="Sensitivity",
        ),
        svg=f"{R}/figures/sobol_indices.svg",
    log:
        f"{R}/logs/sensitivity/figure.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/figure.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/sensitivity_figure.py"


rule sensitivity_indicator:
    input:
        KERNELS,
    output:
        nc=f"{R}/sensitivity/indicator.nc",
        png=report(
            f"{R}/figures/indicator_measures.png",
            caption="../report/indicator.rst",
            category="Sensitivity",
        ),
        svg=f"{R}/figures/indicator_measures.svg",
    log:
        f"{R}/logs/sensitivity/indicator.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/indicator.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(2000),
        runtime=attempt_scaled(30),
    params:
        *config_params("sensitivity_indicator"),
    script:
        "../scripts/sensitivity_indicator.py"


rule sensitivity_summary:
    input:
        sobol=f"{R}/sensitivity/sobol.nc",
        pce=f"{R}/sensitivity/pce.nc",
        indicator=f"{R}/sensitivity/indicator.nc",
    output:
        f"{R}/sensitivity/summary.md",
    log:
        f"{R}/logs/sensitivity/summary.log",
    benchmark:
        f"{R}/benchmarks/sensitivity/summary.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("sensitivity_summary"),
    script:
        "../scripts/sensitivity_summary.py"
