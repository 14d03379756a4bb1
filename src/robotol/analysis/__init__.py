"""robotol.analysis: what matters. Response tables, % improvement, the best factors to tighten (read from the
design, or searched through an evaluation callback), ANOVA with interactions (the model from the design, then the
numbers), pooling and percent contribution, Lenth's method, the zero-error guard, prediction, and measured data
(CSV)."""

from robotol.analysis.anova import AUTO_POOLING_RULE as AUTO_POOLING_RULE
from robotol.analysis.anova import AnovaModel as AnovaModel
from robotol.analysis.anova import AnovaResult as AnovaResult
from robotol.analysis.anova import AnovaRow as AnovaRow
from robotol.analysis.anova import anova as anova
from robotol.analysis.anova import anova_model as anova_model
from robotol.analysis.direct_tightening import DirectTighteningChoice as DirectTighteningChoice
from robotol.analysis.direct_tightening import SetEvaluation as SetEvaluation
from robotol.analysis.direct_tightening import TightenedSet as TightenedSet
from robotol.analysis.direct_tightening import TighteningBasis as TighteningBasis
from robotol.analysis.direct_tightening import direct_tightening as direct_tightening
from robotol.analysis.direct_tightening import tight_and_loose_levels as tight_and_loose_levels
from robotol.analysis.improvement import Improvement as Improvement
from robotol.analysis.improvement import loosest_case as loosest_case
from robotol.analysis.improvement import percent_improvement as percent_improvement
from robotol.analysis.improvement import rms_from_sn as rms_from_sn
from robotol.analysis.lenth import LenthResult as LenthResult
from robotol.analysis.lenth import lenth_analysis as lenth_analysis
from robotol.analysis.measured import Measurements as Measurements
from robotol.analysis.measured import measured_sn as measured_sn
from robotol.analysis.measured import read_measurements as read_measurements
from robotol.analysis.prediction import Prediction as Prediction
from robotol.analysis.prediction import predict as predict
from robotol.analysis.response import FactorResponse as FactorResponse
from robotol.analysis.response import ResponseTable as ResponseTable
from robotol.analysis.response import response_table as response_table
from robotol.analysis.terms import Term as Term
from robotol.analysis.terms import model_term as model_term
from robotol.analysis.terms import parse_term as parse_term
from robotol.analysis.terms import term_name as term_name
from robotol.analysis.tightening import TighteningChoice as TighteningChoice
from robotol.analysis.tightening import best_tightening as best_tightening
from robotol.analysis.zero_error import ZERO_ERROR_WARNING as ZERO_ERROR_WARNING
from robotol.analysis.zero_error import guard_zero_error as guard_zero_error

# isort: split
from robotol.analysis.sensitivity import SOBOL_DISTRIBUTIONS as SOBOL_DISTRIBUTIONS
from robotol.analysis.sensitivity import RankAgreement as RankAgreement
from robotol.analysis.sensitivity import SobolIndices as SobolIndices
from robotol.analysis.sensitivity import anova_importance as anova_importance
from robotol.analysis.sensitivity import rank_agreement as rank_agreement
from robotol.analysis.sensitivity import sobol_indices as sobol_indices
