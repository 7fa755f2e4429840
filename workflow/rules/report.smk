rule summary:
    input:
        unpack(summary_inputs),
    output:
        report(
            f"{R}/summary.md",
            caption="../report/summary.rst",
            category="Summary",
        ),
    log:
        f"{R}/logs/summary.log",
    benchmark:
        f"{R}/benchmarks/summary.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    script:
        "../scripts/summary.py"
