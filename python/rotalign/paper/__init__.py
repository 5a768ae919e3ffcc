"""The source paper reproduced end to end as a report (``rotalign paper``).

He Changjiu et al., "Initial Alignment of Rotation-modulation Strapdown Inertial Navigation
System", Navigation and Control 2016(02): every number it reports beside rotalign's, with the
reason for each difference. One module per section, plus the HTML builder:

* ``rotalign.paper.common`` - PaperConfig, Section/Table/FigureSpec, sensors, seeds, figures
* ``rotalign.paper.modulation`` - a. every error term x scheme; the paper's eqs. 2/5/9/12/15/22
* ``rotalign.paper.single_factor`` - b. heading error vs time per error term (figs. 2-5)
* ``rotalign.paper.comparison`` - c. Monte Carlo of the five schemes (fig. 6)
* ``rotalign.paper.turntable`` - d. 8 headings x 3 installations (table 1)
* ``rotalign.paper.tradeoff`` - e. final heading error vs rotation rate and dwell (section 2)
* ``rotalign.paper.versus`` - f. each paper number beside ours, with the reason
* ``rotalign.paper.literal`` - the paper's set as printed (10 runs, fixed biases) read as a std
  and as an RMS, and the slow-drift cases (both in section c)
* ``rotalign.paper.stats`` - χ² and noncentral χ² CDFs for those readings
* ``rotalign.paper.verdicts`` - the executive summary: every claim with its verdict
* ``rotalign.paper.frontmatter`` - the schemes figure, assumptions, encoder aid, appendix
* ``rotalign.paper.html`` - the self-contained index.html
* ``rotalign.paper.report`` - build_report(config, out_dir): runs a-f, writes the report

Entry point: ``rotalign.paper.report.build_report``.
"""
