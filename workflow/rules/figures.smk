rule figure3:
    input:
        "results/fields/impact_field.nc",
    output:
        png=report(
            "results/figures/figure3_impact_field.png",
            caption="../report/figure3.rst",
            category="Figures",
        ),
        svg="results/figures/figure3_impact_field.svg",
    log:
        "results/logs/figures/figure3.log",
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


rule figure5:
    input:
        f"results/fields/impact_field{CFD_SUFFIX}.nc",
    output:
        png=report(
            "results/figures/figure5_cfd_paper.png",
            caption="../report/figure5.rst",
            category="Figures",
        ),
        svg="results/figures/figure5_cfd_paper.svg",
    log:
        "results/logs/figures/figure5.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        title="Aero model cfd-paper: C_D = 1.2, C_L = 0 (Figure 5 analogue)",
    script:
        "../scripts/field_figure.py"


rule example_trajectories:
    input:
        KERNELS,
    output:
        png=report(
            "results/figures/example_trajectories.png",
            caption="../report/examples.rst",
            category="Figures",
        ),
        svg="results/figures/example_trajectories.svg",
        nc="results/figures/example_trajectories.nc",
    log:
        "results/logs/figures/examples.log",
    conda:
        "../envs/stochsep.yaml"
    threads: 1
    resources:
        mem_mb=attempt_scaled(1000),
        runtime=attempt_scaled(10),
    params:
        config=study_config(),
    script:
        "../scripts/examples.py"
