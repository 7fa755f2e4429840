rule impact_field:
    input:
        evaluations_of_field,
    output:
        report(
            "results/fields/{field}.nc",
            caption="../report/impact_field.rst",
            category="Impact fields",
        ),
    log:
        "results/logs/fields/{field}.log",
    wildcard_constraints:
        field=f"impact_field|impact_field{CFD_SUFFIX}",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
        run=run_of_field,
    script:
        "../scripts/field.py"


rule tables:
    input:
        evaluations=f"results/evaluations/{STUDY}.nc",
        cfd=f"results/evaluations/{STUDY}{CFD_SUFFIX}.nc",
    output:
        csv=report(
            "results/tables/impact_probability.csv",
            caption="../report/table.rst",
            category="Tables",
        ),
        md="results/tables/impact_probability.md",
    log:
        "results/logs/tables.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
    script:
        "../scripts/tables.py"
