rule compile_kernels:
    output:
        KERNELS,
    log:
        f"{R}/logs/compile_kernels.log",
    benchmark:
        f"{R}/benchmarks/compile_kernels.tsv"
    conda:
        "../envs/stochsep.yaml"
    # the calm and the turbulent kernels compile in two processes at once
    threads: 2
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/compile_kernels.py"


rule evaluate:
    input:
        design=f"{R}/design/{{run}}.nc",
        kernels=KERNELS,
    output:
        partial=f"{R}/partials/{{run}}/chunk-{{scatteritem}}.nc",
        # per-trajectory records of the chunk (empty unless `records` keeps some), removed
        # once gather_evaluations has them in the run's evaluations file
        records=temp(f"{R}/records/{{run}}/chunk-{{scatteritem}}.nc"),
    log:
        f"{R}/logs/evaluate/{{run}}/{{scatteritem}}.log",
    benchmark:
        f"{R}/benchmarks/evaluate/{{run}}/{{scatteritem}}.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 2
    resources:
        mem_mb=attempt_scaled(2000),
        runtime=attempt_scaled(60),
    params:
        *config_params("evaluate"),
    script:
        "../scripts/evaluate.py"


rule gather_statistics:
    input:
        partials=gather.evaluate(f"{R}/partials/{{{{run}}}}/chunk-{{scatteritem}}.nc"),
        design=f"{R}/design/{{run}}.nc",
    output:
        f"{R}/statistics/{{run}}.nc",
    log:
        f"{R}/logs/gather_statistics/{{run}}.log",
    benchmark:
        f"{R}/benchmarks/gather_statistics/{{run}}.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(2000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/gather_statistics.py"


rule gather_evaluations:
    input:
        chunks=gather.evaluate(f"{R}/records/{{{{run}}}}/chunk-{{scatteritem}}.nc"),
        design=f"{R}/design/{{run}}.nc",
    output:
        f"{R}/evaluations/{{run}}.nc",
    log:
        f"{R}/logs/gather_evaluations/{{run}}.log",
    benchmark:
        f"{R}/benchmarks/gather_evaluations/{{run}}.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(4000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/gather.py"
