# Reference values of gaitkit's linear mixed models: R's lme4 + lmerTest (REML,
# Satterthwaite df), generated once and stored beside this script
# (lmm_cases.csv: the observations; lmm_reference.json: the fits).
#
#   gaitkit params --out /tmp/lmm-params.csv
#   gaitkit params --study data/studies/orthosis-paired.toml --out /tmp/lmm-params-paired.csv
#   Rscript tests/reference/lmm_reference.R /tmp/lmm-params.csv /tmp/lmm-params-paired.csv
#
# R 4.2, lme4 1.1-31, lmerTest 3.1-3 (Debian bookworm's r-cran-lme4, r-cran-lmertest).
# The optimiser's tolerances are tightened (below) so that the stored fit is the REML
# optimum to ~1e-10, not lme4's default stopping point (~1e-6 on theta): gaitkit is
# compared with it to 1e-6 relative on estimate, SE and df and 1e-6 absolute on p.
#
# Cases:
#   sample_unpaired     data/sample: knee_flexion over stance, hemiplegia (a) vs
#                       diplegia (b), every included leg; value ~ factor + (1 | patient)
#   sample_paired       data/sample-paired (orthosis-paired study): diplegia, knee
#                       flexion over stance, barefoot (a) vs afo (b), the legs with both;
#                       value ~ factor + (1 | patient/side)
#   unbalanced          synthetic (seeded): 1 to 4 observations per leg, 1 or 2 legs
#                       per patient, both levels mixed within patients; (1 | patient/side)
#   singular            synthetic (seeded): no patient effect, the between-patient
#                       variance is estimated at 0 (isSingular TRUE); (1 | patient)
#   unpaired_small      synthetic: 7 patients, 1 or 2 legs each, (1 | patient)
suppressPackageStartupMessages({
  library(lme4)
  library(lmerTest)
  library(jsonlite)
})
args <- commandArgs(trailingOnly = TRUE)
stopifnot(length(args) == 2)

params <- read.csv(args[1], stringsAsFactors = FALSE)
paired <- read.csv(args[2], stringsAsFactors = FALSE)

cases <- list()

s <- params[params$group %in% c("hemiplegia", "diplegia"), ]
cases$sample_unpaired <- data.frame(
  patient = s$patient_id, leg = paste(s$patient_id, s$side, sep = ":"),
  a = s$group == "hemiplegia", value = s$knee_flexion_stance_deg)

p <- paired[paired$group == "diplegia", ]
key <- paste(p$patient_id, p$side, p$visit_date)
both <- key %in% key[p$condition == "barefoot"] & key %in% key[p$condition == "afo"]
p <- p[both & p$condition %in% c("barefoot", "afo"), ]
cases$sample_paired <- data.frame(
  patient = p$patient_id, leg = paste(p$patient_id, p$side, sep = ":"),
  a = p$condition == "barefoot", value = p$knee_flexion_stance_deg)

set.seed(20251224)
rows <- list()
for (i in 1:12) {
  u <- rnorm(1, 0, 3)
  for (side in c("L", "R")[seq_len(sample(1:2, 1))]) {
    w <- rnorm(1, 0, 2)
    for (j in seq_len(sample(1:4, 1))) {
      a <- runif(1) < 0.5
      rows[[length(rows) + 1]] <- data.frame(
        patient = sprintf("U%02d", i), leg = sprintf("U%02d:%s", i, side), a = a,
        value = 20 + 2.5 * a + u + w + rnorm(1, 0, 1.5))
    }
  }
}
cases$unbalanced <- do.call(rbind, rows)
# Both levels within some leg (else the leg term is not identifiable from the rows).
stopifnot(any(tapply(cases$unbalanced$a, cases$unbalanced$leg, function(x) length(unique(x))) == 2))

set.seed(7)
rows <- list()
for (i in 1:10) {
  for (side in c("L", "R")) {
    rows[[length(rows) + 1]] <- data.frame(
      patient = sprintf("Z%02d", i), leg = sprintf("Z%02d:%s", i, side), a = side == "L",
      value = 10 + 1 * (side == "L") + rnorm(1, 0, 2))
  }
}
cases$singular <- do.call(rbind, rows)

cases$unpaired_small <- data.frame(
  patient = c("A", "A", "B", "C", "C", "D", "E", "E", "F", "G", "G"),
  leg = c("A:L", "A:R", "B:R", "C:L", "C:R", "D:L", "E:L", "E:R", "F:R", "G:L", "G:R"),
  a = c(TRUE, TRUE, TRUE, FALSE, FALSE, TRUE, FALSE, FALSE, TRUE, FALSE, FALSE),
  value = c(12.1, 13.4, 9.8, 7.5, 8.9, 11.0, 6.2, 7.9, 10.4, 9.1, 8.0))

ctrl <- lmerControl(optimizer = "nloptwrap", calc.derivs = FALSE,
                    optCtrl = list(xtol_abs = 1e-14, ftol_abs = 1e-16,
                                   xtol_rel = 1e-14, ftol_rel = 1e-16, maxeval = 1e5))

fit_case <- function(d) {
  d$factor <- factor(ifelse(d$a, "a", "b"), levels = c("b", "a"))
  leg_obs <- max(table(d$leg)) > 1
  legs_per_patient <- max(tapply(d$leg, d$patient, function(x) length(unique(x))))
  leg_term <- leg_obs && legs_per_patient > 1
  f <- if (leg_term) value ~ factor + (1 | patient) + (1 | patient:leg) else value ~ factor + (1 | patient)
  m <- lmer(f, data = d, REML = TRUE, control = ctrl)
  co <- summary(m, ddf = "Satterthwaite")$coefficients
  est <- co["factora", "Estimate"]; se <- co["factora", "Std. Error"]
  df <- co["factora", "df"]
  vc <- as.data.frame(VarCorr(m))
  vp <- vc$vcov[vc$grp == "patient"]
  vl <- if (leg_term) vc$vcov[vc$grp == "patient:leg"] else NULL
  vr <- vc$vcov[vc$grp == "Residual"]
  q <- qt(0.975, df)
  out <- list(
    model = if (leg_term) "value ~ factor + (1 | patient/side)" else "value ~ factor + (1 | patient)",
    estimate = est, se = se, df = df, t = co["factora", "t value"],
    p = co["factora", "Pr(>|t|)"], ci_low = est - q * se, ci_high = est + q * se,
    variance_patient = vp, variance_residual = vr,
    icc = vp / (vp + (if (leg_term) vl else 0) + vr),
    n = nrow(d), n_patients = length(unique(d$patient)),
    singular = isSingular(m), reml_criterion = REMLcrit(m), theta = unname(getME(m, "theta")))
  if (leg_term) out$variance_leg <- vl
  out
}

ref <- lapply(cases, fit_case)
all <- do.call(rbind, lapply(names(cases), function(n) cbind(case = n, cases[[n]])))
all$value <- sprintf("%.17g", all$value)
dir <- dirname(sub("--file=", "", grep("--file=", commandArgs(FALSE), value = TRUE)))
write.csv(all, file.path(dir, "lmm_cases.csv"), row.names = FALSE, quote = FALSE)
writeLines(toJSON(list(
  source = "R 4.2 lme4 1.1-31 + lmerTest 3.1-3, REML, Satterthwaite; tests/reference/lmm_reference.R",
  cases = ref), auto_unbox = TRUE, digits = NA, pretty = TRUE),
  file.path(dir, "lmm_reference.json"))
