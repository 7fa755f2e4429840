rule sample:
    output:
        "results/samples/{run}.nc",
    log:
        "results/logs/sample/{run}.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
    script:
        "../scripts/sample.py"
