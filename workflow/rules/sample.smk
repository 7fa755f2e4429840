rule sample:
    output:
        "results/samples/{run}.nc",
    log:
        "results/logs/sample/{run}.log",
    conda:
        "../envs/stochsep.yaml"
    params:
        config=study_config(),
    script:
        "../scripts/sample.py"
