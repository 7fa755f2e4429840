rule summary:
    input:
        unpack(summary_inputs),
    output:
        report(
            "results/summary.md",
            caption="../report/summary.rst",
            category="Summary",
        ),
    log:
        "results/logs/summary.log",
    conda:
        "../envs/stochsep.yaml"
    script:
        "../scripts/summary.py"
