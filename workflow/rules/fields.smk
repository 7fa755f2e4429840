rule impact_field:
    input:
        statistics_of_field,
    output:
        report(
            f"{R}/fields/{{field}}.nc",
            caption="../report/impact_field.rst",
            category="Impact fields",
        ),
    log:
        f"{R}/logs/fields/{{field}}.log",
    benchmark:
        f"{R}/benchmarks/fields/{{field}}.tsv"
    wildcard_constraints:
        field="|".join(RUN_OF_FIELD),
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("impact_field"),
    script:
        "../scripts/field.py"


rule tables:
    input:
        unpack(statistics_of_runs),
    output:
        csv=report(
            f"{R}/tables/impact_probability.csv",
            caption="../report/table.rst",
            category="Tables",
        ),
        md=f"{R}/tables/impact_probability.md",
    log:
        f"{R}/logs/tables.log",
    benchmark:
        f"{R}/benchmarks/tables.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("tables"),
    script:
        "../scripts/tables.py"
