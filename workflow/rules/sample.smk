rule sample:
    output:
        f"{R}/design/{{run}}.nc",
    log:
        f"{R}/logs/sample/{{run}}.log",
    benchmark:
        f"{R}/benchmarks/sample/{{run}}.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("sample"),
    script:
        "../scripts/sample.py"
