## Reference values for draftlab::stats::against_replicates (tests/stats/replicate_noise_test.cpp).
## Regenerate from the repository root with
##     Rscript tests/stats/reference/replicate_noise/make_replicate_noise.R
## (Debian: r-base-core). For each dataset: the runs' treatments (speed, rake, depth; blocks are
## replicates), the pooled within-treatment sd on N - T df, the RMSE of the runs about their own
## treatment means (the floor: no prediction constant within a treatment does better), the RMS of
## the prediction's distance from the treatment means (weighted by runs, so that
## RMSE^2 = floor^2 + lack^2), and the lack-of-fit F = [sum_t n_t (p_t - ybar_t)^2 / T] / s^2 on
## (T, N - T) df with both tails: P(F >= f), the prediction is farther from the means than the
## replicates allow; P(F <= f), it is nearer than even the true means would be (normal errors).
args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
root <- normalizePath(file.path(here, "..", "..", "..", ".."))

one <- function(name, d, predicted) {
  key <- interaction(d$speed_kph, d$rake_deg, d$depth_cm, drop = TRUE)
  y <- d$measured_kN_per_cm
  ybar <- ave(y, key)
  N <- length(y); T <- nlevels(key)
  ss_within <- sum((y - ybar)^2)
  s2 <- ss_within / (N - T)
  lack_ss <- sum((predicted - ybar)^2)
  f <- (lack_ss / T) / s2
  data.frame(dataset = name, runs = N, treatments = T, df_within = N - T, within_sd = sqrt(s2),
             floor_rmse = sqrt(ss_within / N), lack_rms = sqrt(lack_ss / N),
             rmse = sqrt(mean((y - predicted)^2)), f = f, df1 = T, df2 = N - T,
             p_farther = pf(f, T, N - T, lower.tail = FALSE), p_closer = pf(f, T, N - T))
}

b <- read.csv(file.path(root, "data", "thesis", "thesis_appendix_b_specific_draft.csv"))
u <- read.csv(file.path(root, "tests", "stats", "reference", "datasets", "unbalanced.csv"))
## unbalanced.csv's predicted column varies within a treatment; its treatment means stand in as a
## prediction constant within each treatment (what the check needs), shifted by 0.01.
u_pred <- ave(u$predicted_kN_per_cm, interaction(u$speed_kph, u$rake_deg, u$depth_cm, drop = TRUE)) + 0.01
out <- rbind(one("thesis_edem", b, b$predicted_kN_per_cm), one("unbalanced_shifted_means", u, u_pred))
for (n in names(out)) if (is.numeric(out[[n]])) out[[n]] <- sprintf("%.17g", out[[n]])
write.csv(out, file.path(here, "replicate_noise.csv"), row.names = FALSE, quote = TRUE)

## Printed only (the README quotes it): the same distance of the EDEM column about the additive
## treatment + block model's residual sd, which leaves the blocks' own differences out of s.
key <- interaction(b$speed_kph, b$rake_deg, b$depth_cm, drop = TRUE)
fit <- lm(b$measured_kN_per_cm ~ key + factor(b$block))
gap <- tapply(b$predicted_kN_per_cm, key, mean) - tapply(b$measured_kN_per_cm, key, mean)
z2 <- sum((gap / (summary(fit)$sigma / 2))^2)
cat(sprintf("additive model: residual sd %.4f on %d df; EDEM sum of squared standard distances %.2f (chi-square, 24 df: P(<=) = %.2g)\n",
            summary(fit)$sigma, fit$df.residual, z2, pchisq(z2, 24)))
