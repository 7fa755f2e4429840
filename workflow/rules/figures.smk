rule figure3:
    input:
        field=f"{R}/fields/impact_field.nc",
        table=f"{R}/tables/impact_probability.csv",
    output:
        png=report(
            f"{R}/figures/figure3_impact_field.png",
            caption="../report/figure3.rst",
            category="Figures",
        ),
        svg=f"{R}/figures/figure3_impact_field.svg",
    log:
        f"{R}/logs/figures/figure3.log",
    benchmark:
        f"{R}/benchmarks/figures/figure3.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        title="Impact probability over the release envelope (Figure 3 analogue)",
    script:
        "../scripts/field_figure.py"


rule variant_figure:
    input:
        field=field_of_figure,
        table=f"{R}/tables/impact_probability.csv",
    output:
        png=report(
            f"{R}/figures/{{figure}}.png",
            caption="../report/figure5.rst",
            category="Figures",
        ),
        svg=f"{R}/figures/{{figure}}.svg",
    log:
        f"{R}/logs/figures/{{figure}}.log",
    benchmark:
        f"{R}/benchmarks/figures/{{figure}}.tsv"
    wildcard_constraints:
        figure="|".join(FIGURE_OF_VARIANT) or "no-variant",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        title=title_of_figure,
    script:
        "../scripts/field_figure.py"


rule example_trajectories:
    input:
        KERNELS,
    output:
        png=report(
            f"{R}/figures/example_trajectories.png",
            caption="../report/examples.rst",
            category="Figures",
        ),
        svg=f"{R}/figures/example_trajectories.svg",
        nc=f"{R}/figures/example_trajectories.nc",
    log:
        f"{R}/logs/figures/examples.log",
    benchmark:
        f"{R}/benchmarks/figures/examples.tsv"
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        *config_params("example_trajectories"),
    script:
        "../scripts/examples.py"
