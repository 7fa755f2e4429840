rule compile_kernels:
    output:
        KERNELS,
    log:
        "results/logs/compile_kernels.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/compile_kernels.py"


rule evaluate:
    input:
        "results/samples/{run}.nc",
        KERNELS,
    output:
        "results/evaluations/{run}/chunk-{scatteritem}.nc",
    log:
        "results/logs/evaluate/{run}/{scatteritem}.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(1500),
        runtime=attempt_scaled(20),
    params:
        config=study_config(),
    script:
        "../scripts/evaluate.py"


rule gather_evaluations:
    input:
        chunks=gather.evaluate("results/evaluations/{{run}}/chunk-{scatteritem}.nc"),
        samples="results/samples/{run}.nc",
    output:
        "results/evaluations/{run}.nc",
    log:
        "results/logs/gather/{run}.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(4000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/gather.py"
