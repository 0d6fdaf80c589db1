# Reference values for tests/models, computed independently of the C++ code: the wedge is
# solved from its two equilibrium equations (not from the N-factor formulas) and the failure
# angle is found on a fine grid (not by golden-section search).
# Run: Rscript tests/models/reference/analytical_reference.R  (R 4.x, base only)
deg <- pi / 180
cot <- function(x) 1 / tan(x)

# 2D wedge (McKyes 1985 ch. 4 free body), per unit width: tool force P inclined at delta to the
# face normal, reaction R at phi to the failure-plane normal; a 2x2 linear system for a given beta.
wedge_2d_P <- function(alpha, delta, phi, beta, gamma, c, ca, q, d) {
  W <- 0.5 * gamma * d^2 * (cot(alpha) + cot(beta))
  # unknowns P (tool on soil) and R (soil reaction on the failure plane)
  A <- rbind(c(sin(alpha + delta), -sin(beta + phi)),
             c(cos(alpha + delta),  cos(beta + phi)))
  b <- c(c * d * cot(beta) - ca * d * cot(alpha),
         W + c * d + ca * d + q * d * (cot(alpha) + cot(beta)))
  solve(A, b)[1]
}

min_on_grid <- function(f, lo, hi, n = 200001) {
  x <- seq(lo, hi, length.out = n)
  v <- sapply(x, f)
  x[which.min(v)]
}

cat("== 2D worked example (alpha 60, delta 20, phi 35, d 0.5 m, w 1 m, rho 1800 kg/m3, g 9.81)\n")
g <- 9.81; gamma <- 1800 * g
f <- function(b) wedge_2d_P(60 * deg, 20 * deg, 35 * deg, b, gamma, 0, 0, 0, 0.5)
beta <- min_on_grid(f, 1 * deg, (180 - 60 - 20 - 35) * deg - 1e-6, 20001)
P <- f(beta)
cat(sprintf("beta_deg=%.4f P_N=%.3f H_N=%.3f V_down_N=%.3f N_gamma=%.6f\n", beta / deg, P,
            P * sin(80 * deg), P * cos(80 * deg), P / (gamma * 0.25)))
f2 <- function(b) wedge_2d_P(60 * deg, 20 * deg, 35 * deg, b, gamma, 10e3, 5e3, 0, 0.5)
beta2 <- min_on_grid(f2, 1 * deg, 65 * deg - 1e-6, 20001)
cat(sprintf("with c=10 kPa, ca=5 kPa: beta_deg=%.4f P_N=%.3f\n", beta2 / deg, f2(beta2)))

cat("== McKyes-Ali 3D, thesis soil (rho 1322.5, c 3 kPa, phi 10, delta 20/3, ca 0), alpha 75, d 0.25 m, w 0.05 m\n")
g0 <- 9.80665
mckyes3d <- function(alpha, delta, phi, beta, d, w) {
  r <- d * (cot(alpha) + cot(beta))
  rho <- acos(d * cot(alpha) / r)
  s <- r / w * sin(rho)
  D <- cos(alpha + delta) + sin(alpha + delta) * cot(beta + phi)
  c(ng = r / (2 * d) * (1 + 2 * s / 3) / D,
    nc = (1 + cot(beta) * cot(beta + phi)) * (1 + s) / D,
    nq = r / d * (1 + s) / D,
    na = (1 - cot(alpha) * cot(beta + phi)) / D,
    r = r, rho = rho)
}
a <- 75 * deg; dl <- 20 / 3 * deg; ph <- 10 * deg; d <- 0.25; w <- 0.05
hi <- min(pi / 2, pi - a - dl - ph) - 1e-6
beta3 <- min_on_grid(function(b) mckyes3d(a, dl, ph, b, d, w)[["ng"]], 1e-6, hi)
fac <- mckyes3d(a, dl, ph, beta3, d, w)
gam <- 1322.5 * g0
P3 <- w * (gam * d^2 * fac[["ng"]] + 3000 * d * fac[["nc"]])
cat(sprintf("beta_deg=%.4f N_gamma=%.5f N_c=%.5f N_q=%.5f N_a=%.5f rho_deg=%.4f draft_kN=%.6f\n",
            beta3 / deg, fac[["ng"]], fac[["nc"]], fac[["nq"]], fac[["na"]], fac[["rho"]] / deg,
            P3 * sin(a + dl) / 1000))
tot <- function(b) { f <- mckyes3d(a, dl, ph, b, d, w); w * (gam * d^2 * f[["ng"]] + 3000 * d * f[["nc"]]) }
beta4 <- min_on_grid(tot, 1e-6, hi)
cat(sprintf("Perumpral (min total): beta_deg=%.4f draft_kN=%.6f\n", beta4 / deg, tot(beta4) * sin(a + dl) / 1000))

cat("== Thesis EDEM column against measured (Appendix B), kN/cm\n")
x <- read.csv(file.path(Sys.getenv("DRAFTLAB_SOURCE_DIR", "."), "data/thesis/thesis_appendix_b_specific_draft.csv"))
e <- x$predicted_kN_per_cm - x$measured_kN_per_cm
cat(sprintf("n=%d rmse=%.6f mae=%.6f bias=%.6f r2=%.6f r=%.6f\n", nrow(x), sqrt(mean(e^2)), mean(abs(e)), mean(e),
            1 - sum(e^2) / sum((x$measured_kN_per_cm - mean(x$measured_kN_per_cm))^2),
            cor(x$measured_kN_per_cm, x$predicted_kN_per_cm)))
