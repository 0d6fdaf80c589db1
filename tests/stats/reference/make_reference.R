## Reference values for draftlab::stats on datasets of its own (tests/stats/r_reference_test.cpp).
## Regenerate from the repository root with
##     Rscript tests/stats/reference/make_reference.R
## (Debian: r-base-core and r-cran-car). It writes the datasets to datasets/*.csv (same layout as
## the thesis's Appendix B, but unbalanced, with ties, with replicates) and, per dataset, the
## SPSS-equivalent analyses into <dataset>/*.csv with 17 significant digits.
## The recipe that matches SPSS (K-S without Lilliefors correction, Type III SS with contr.sum)
## is the one the project's oracle established for the thesis tables.
options(contrasts = c("contr.sum", "contr.poly"))
suppressPackageStartupMessages(library(car))

args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))

fmt <- function(df) {
  for (n in names(df)) if (is.numeric(df[[n]])) df[[n]] <- ifelse(is.na(df[[n]]), "NA", sprintf("%.17g", df[[n]]))
  df
}
write_ref <- function(df, dir, name) {
  dir.create(file.path(here, dir), showWarnings = FALSE)
  write.csv(fmt(df), file.path(here, dir, name), row.names = FALSE, quote = TRUE)
}

## ---- datasets ----------------------------------------------------------------------------
## A draft surface shaped like the thesis's (rises with depth and speed, U-shaped in rake),
## block effects, noise; predicted = a smoothed version with its own error.
make_design <- function(blocks, speeds, rakes, depths, reps = 1) {
  d <- expand.grid(rep = seq_len(reps), depth_cm = depths, rake_deg = rakes, speed_kph = speeds, block = blocks)
  d[, c("block", "speed_kph", "rake_deg", "depth_cm", "rep")]
}
surface <- function(d) {
  0.03 * d$depth_cm + 0.0012 * d$depth_cm * (d$speed_kph - 3) + 0.00025 * (d$rake_deg - 45)^2 +
    0.02 * (d$block - 2)
}

set.seed(20241212)
## unbalanced: the thesis design (4 x 2 x 4 x 3, 96 runs) with 7 runs missing.
u <- make_design(1:4, c(3, 5), c(30, 45, 60, 75), c(15, 25, 40))
u$measured_kN_per_cm <- round(surface(u) + rnorm(nrow(u), 0, 0.05), 3)
u$predicted_kN_per_cm <- round(surface(u) + rnorm(nrow(u), 0.01, 0.04), 3)
u <- u[-sample(nrow(u), 7), ]
write.csv(u[, c("block", "speed_kph", "rake_deg", "depth_cm", "measured_kN_per_cm", "predicted_kN_per_cm")],
          file.path(here, "datasets", "unbalanced.csv"), row.names = FALSE, quote = FALSE)

## tied: the thesis design with values to one decimal, so every block has many ties, and one run missing.
t <- make_design(1:4, c(3, 5), c(30, 45, 60, 75), c(15, 25, 40))
t$measured_kN_per_cm <- round(surface(t) + rnorm(nrow(t), 0, 0.08), 1)
t$predicted_kN_per_cm <- round(surface(t) + rnorm(nrow(t), 0, 0.05), 1)
t <- t[-17, ]
write.csv(t[, c("block", "speed_kph", "rake_deg", "depth_cm", "measured_kN_per_cm", "predicted_kN_per_cm")],
          file.path(here, "datasets", "tied.csv"), row.names = FALSE, quote = FALSE)

## replicated: 3 blocks x 2 speeds x 2 rakes x 3 depths, two runs per cell, 5 runs missing,
## columns in another order and extra columns (run_order, a note) that the analysis ignores.
r <- make_design(1:3, c(3, 5), c(30, 60), c(15, 25, 40), reps = 2)
r$measured_kN_per_cm <- round(surface(r) + rnorm(nrow(r), 0, 0.06), 3)
r$predicted_kN_per_cm <- round(surface(r) * 1.05 + rnorm(nrow(r), 0, 0.03), 3)
r <- r[-sample(nrow(r), 5), ]
r$run_order <- sample(nrow(r))
r$note <- ifelse(r$rep == 1, "first", "second")
write.csv(r[, c("run_order", "depth_cm", "rake_deg", "speed_kph", "block", "predicted_kN_per_cm", "measured_kN_per_cm", "note")],
          file.path(here, "datasets", "replicated.csv"), row.names = FALSE, quote = FALSE)

## ---- analyses ----------------------------------------------------------------------------
## P(K > z), Kolmogorov limiting distribution, summed to double precision.
kolmogorov_p <- function(z) {
  if (z <= 0) return(1)
  if (z < 1) { k <- 1:50; return(1 - sqrt(2 * pi) / z * sum(exp(-(2 * k - 1)^2 * pi^2 / (8 * z^2)))) }
  k <- 1:100
  min(max(2 * sum((-1)^(k - 1) * exp(-2 * k^2 * z^2)), 0), 1)
}
spss_ks <- function(x) {
  x <- sort(x); n <- length(x); m <- mean(x); s <- sd(x)
  Fx <- pnorm(x, m, s)
  dpos <- max((1:n) / n - Fx); dneg <- -max(Fx - (0:(n - 1)) / n)
  D <- max(dpos, -dneg); Z <- sqrt(n) * D
  kt <- suppressWarnings(ks.test(x, "pnorm", m, s, exact = FALSE))
  data.frame(n = n, mean = m, sd = s, d_absolute = D, d_positive = dpos, d_negative = dneg, z = Z,
             p = kolmogorov_p(Z), ks_test_d = unname(kt$statistic), ks_test_p = kt$p.value)
}

prep <- function(d) {
  d$block <- factor(d$block); d$speed <- factor(d$speed_kph)
  d$rake <- factor(d$rake_deg); d$depth <- factor(d$depth_cm)
  d
}

## Type III table as SPSS prints it, from drop1 (contr.sum), cross-checked against car::Anova.
spss_anova <- function(d, y, rhs) {
  d$y <- d[[y]]
  fit <- lm(as.formula(paste("y ~", rhs)), data = d)
  stopifnot(!any(is.na(coef(fit))))          # every term estimable
  dr <- drop1(fit, scope = . ~ ., test = "F")
  ca <- car::Anova(fit, type = 3)
  rss <- deviance(fit); dfe <- df.residual(fit); mse <- rss / dfe; n <- nrow(d)
  terms <- rownames(dr)[-1]
  stopifnot(isTRUE(all.equal(dr[terms, "Sum of Sq"], ca[terms, "Sum Sq"], tolerance = 1e-10)))
  ss_int <- summary(fit)$coefficients["(Intercept)", "t value"]^2 * mse
  stopifnot(isTRUE(all.equal(ss_int, ca["(Intercept)", "Sum Sq"], tolerance = 1e-10)))
  ss_cm <- sum((fitted(fit) - mean(d$y))^2); df_cm <- n - 1 - dfe
  tab <- data.frame(
    source = c(terms, "Intercept", "Corrected Model", "Model", "Error", "Total", "Corrected Total"),
    ss = c(dr[terms, "Sum of Sq"], ss_int, ss_cm, sum(fitted(fit)^2), rss, sum(d$y^2), sum((d$y - mean(d$y))^2)),
    df = c(dr[terms, "Df"], 1, df_cm, df_cm + 1, dfe, n, n - 1), stringsAsFactors = FALSE)
  tab$ms <- tab$ss / tab$df
  untested <- tab$source %in% c("Error", "Total", "Corrected Total")
  tab$f <- ifelse(untested, NA, tab$ms / mse)
  tab$p <- ifelse(untested, NA, pf(tab$f, tab$df, dfe, lower.tail = FALSE))
  tab$ms[tab$source %in% c("Total", "Corrected Total")] <- NA
  tab$car_ss <- c(ca[terms, "Sum Sq"], ca["(Intercept)", "Sum Sq"], rep(NA, 5))
  tab$car_p <- c(ca[terms, "Pr(>F)"], ca["(Intercept)", "Pr(>F)"], rep(NA, 5))
  r2 <- ss_cm / sum((d$y - mean(d$y))^2); r2u <- sum(fitted(fit)^2) / sum(d$y^2)
  list(table = tab, r2 = data.frame(r2 = r2, r2_adj = 1 - (1 - r2) * (n - 1) / dfe,
                                    r2_uncorrected = r2u, r2_adj_uncorrected = 1 - (1 - r2u) * n / dfe))
}

## Models: name, the C++ --terms list, the R right-hand side.
models <- list(
  unbalanced = list(c("default", "", "(block + speed + rake + depth)^2"),
                    c("three_way", "block,speed*rake*depth", "block + speed*rake*depth"),
                    c("main", "block,speed,rake,depth", "block + speed + rake + depth")),
  tied = list(c("default", "", "(block + speed + rake + depth)^2")),
  replicated = list(c("default", "", "(block + speed + rake + depth)^2"),
                    c("full", "block,speed*rake*depth,block:speed", "block + speed*rake*depth + block:speed"),
                    c("ancova", "block,depth*run_order", "block + depth*run_order")))

for (name in names(models)) {
  d <- prep(read.csv(file.path(here, "datasets", paste0(name, ".csv"))))
  vars <- c("measured_kN_per_cm", "predicted_kN_per_cm")
  ks <- do.call(rbind, lapply(vars, function(v) do.call(rbind, c(
    lapply(levels(d$block), function(b) cbind(variable = v, group = paste0("block=", b), spss_ks(d[[v]][d$block == b]))),
    list(cbind(variable = v, group = "all", spss_ks(d[[v]])))))))
  write_ref(ks, name, "ks.csv")

  mlist <- do.call(rbind, lapply(models[[name]], function(m) data.frame(model = m[1], terms = m[2], formula = m[3])))
  write_ref(mlist, name, "models.csv")
  for (m in models[[name]]) for (v in vars) {
    a <- spss_anova(d, v, m[3])
    write_ref(a$table, name, paste0("anova_", m[1], "_", v, ".csv"))
    write_ref(a$r2, name, paste0("anova_r2_", m[1], "_", v, ".csv"))
  }

  a <- d$measured_kN_per_cm; b <- d$predicted_kN_per_cm
  tt <- t.test(a, b, paired = TRUE)
  write_ref(data.frame(n = length(a), mean = mean(a - b), sd = sd(a - b), se = sd(a - b) / sqrt(length(a)),
                       ci_lower = tt$conf.int[1], ci_upper = tt$conf.int[2], t = unname(tt$statistic),
                       df = unname(tt$parameter), p = tt$p.value), name, "paired_t.csv")

  f <- lm(a ~ b); s <- summary(f); cf <- s$coefficients
  write_ref(data.frame(n = length(a), intercept = cf[1, 1], slope = cf[2, 1], se_intercept = cf[1, 2], se_slope = cf[2, 2],
                       t_intercept = cf[1, 3], p_intercept = cf[1, 4], t_slope = cf[2, 3], p_slope = cf[2, 4],
                       r = cor(a, b), r2 = s$r.squared, r2_adj = s$adj.r.squared, sigma = s$sigma,
                       f = unname(s$fstatistic[1]), p = pf(s$fstatistic[1], 1, s$fstatistic[3], lower.tail = FALSE)),
            name, "regression.csv")
  at <- data.frame(b = c(0, 0.25, 0.8, 1.5, 2.5, 4))
  ci <- predict(f, at, interval = "confidence", se.fit = TRUE); pr <- predict(f, at, interval = "prediction")
  write_ref(data.frame(x = at$b, fit = ci$fit[, "fit"], se_fit = ci$se.fit, confidence_lower = ci$fit[, "lwr"],
                       confidence_upper = ci$fit[, "upr"], prediction_lower = pr[, "lwr"], prediction_upper = pr[, "upr"]),
            name, "bands.csv")

  ## Polynomials: measured on predicted (many distinct x) of degree 1-4, and on rake angle of
  ## degree 1-3 (few distinct x, many replicates).
  poly <- list()
  for (xn in c("predicted_kN_per_cm", "rake_deg")) {
    x <- d[[xn]]
    for (deg in 1:(if (xn == "rake_deg") length(unique(x)) - 1 else 4)) {
      pf_ <- lm(a ~ poly(x, deg, raw = TRUE)); sp <- summary(pf_); co <- unname(coef(pf_))
      poly[[length(poly) + 1]] <- data.frame(x = xn, degree = deg, a0 = co[1], a1 = co[2],
        a2 = if (deg >= 2) co[3] else NA, a3 = if (deg >= 3) co[4] else NA, a4 = if (deg >= 4) co[5] else NA,
        ss_residual = deviance(pf_), r2 = sp$r.squared, r2_adj = sp$adj.r.squared, sigma = sp$sigma)
    }
  }
  write_ref(do.call(rbind, poly), name, "polynomial.csv")
}
cat("R:", R.version.string, " car:", as.character(packageVersion("car")), "\n")
