PROFILE_FIELDS = f"{RESULTS}/fields/profiles/alpha_{scenes.alpha_label(PROFILES['alpha'])}.npz"
FIGURE_ALPHA = scenes.alpha_label(DECAY["figure_alpha"])


def figure(number):
    """Both files of one figure; the PNG goes into the report with its caption."""
    png = f"{RESULTS}/figures/fig{number}.png"
    return {
        "png": report(png, caption=f"../report/fig{number}.rst", category="Figures"),
        "pdf": f"{RESULTS}/figures/fig{number}.pdf",
    }


rule plot_fig1:
    input:
        PROFILE_FIELDS,
    output:
        **figure(1),
    params:
        field="w",
        reflection_time=reflection_time(PROFILES),
    log:
        f"{RESULTS}/logs/plot/fig1.log",
    script:
        "../../scripts/plot_profiles.py"


rule plot_fig2:
    input:
        PROFILE_FIELDS,
    output:
        **figure(2),
    params:
        field="v",
        reflection_time=reflection_time(PROFILES),
    log:
        f"{RESULTS}/logs/plot/fig2.log",
    script:
        "../../scripts/plot_profiles.py"


rule plot_fig3:
    input:
        peaks=f"{RESULTS}/peaks/alpha_{FIGURE_ALPHA}.csv",
        fits=f"{RESULTS}/exponents/alpha_{FIGURE_ALPHA}_fits.csv",
    output:
        **figure(3),
    params:
        field="w",
    log:
        f"{RESULTS}/logs/plot/fig3.log",
    script:
        "../../scripts/plot_local_exponents.py"


rule plot_fig4:
    input:
        peaks=f"{RESULTS}/peaks/alpha_{FIGURE_ALPHA}.csv",
        fits=f"{RESULTS}/exponents/alpha_{FIGURE_ALPHA}_fits.csv",
    output:
        **figure(4),
    params:
        field="v",
    log:
        f"{RESULTS}/logs/plot/fig4.log",
    script:
        "../../scripts/plot_local_exponents.py"


rule plot_fig5:
    input:
        exponents=f"{RESULTS}/exponents.csv",
        table=f"{RESULTS}/table1.csv",
    output:
        **figure(5),
    params:
        beta="beta1",
    log:
        f"{RESULTS}/logs/plot/fig5.log",
    script:
        "../../scripts/plot_exponents.py"


rule plot_fig6:
    input:
        exponents=f"{RESULTS}/exponents.csv",
        table=f"{RESULTS}/table1.csv",
    output:
        **figure(6),
    params:
        beta="beta2",
    log:
        f"{RESULTS}/logs/plot/fig6.log",
    script:
        "../../scripts/plot_exponents.py"


rule plot_fig7:
    input:
        expand(f"{RESULTS}/pulses/alpha_{{alpha}}.csv", alpha=labels(COLLAPSE)),
    output:
        **figure(7),
    log:
        f"{RESULTS}/logs/plot/fig7.log",
    script:
        "../../scripts/plot_collapse.py"
