"""robotol.design."""

from robotol.design.arrays import OrthogonalArray as OrthogonalArray
from robotol.design.assignment import Alias as Alias
from robotol.design.assignment import Assignment as Assignment
from robotol.design.assignment import FactorPlacement as FactorPlacement
from robotol.design.assignment import InteractionPlacement as InteractionPlacement
from robotol.design.assignment import choose_array as choose_array
from robotol.design.catalogue import catalogue_names as catalogue_names
from robotol.design.catalogue import get_array as get_array
from robotol.design.factorial import full_factorial as full_factorial
from robotol.design.interactions import InteractionTable as InteractionTable
from robotol.design.interactions import interaction_columns as interaction_columns
from robotol.design.interactions import interaction_table as interaction_table

# isort: split
from robotol.design.experiment import CrossedExperiment as CrossedExperiment
from robotol.design.experiment import crossed_experiment as crossed_experiment
from robotol.design.experiment import scaled_deviations as scaled_deviations
from robotol.design.factors import ToleranceCases as ToleranceCases
from robotol.design.factors import ToleranceFactor as ToleranceFactor
from robotol.design.factors import parameter_flat_indices as parameter_flat_indices
from robotol.design.factors import parse_parameter as parse_parameter
from robotol.design.factors import tolerance_cases as tolerance_cases
from robotol.design.factors import tolerance_factor as tolerance_factor
from robotol.design.inner import InnerDesign as InnerDesign
from robotol.design.inner import full_factorial_design as full_factorial_design
from robotol.design.inner import inner_design as inner_design
from robotol.design.noise import NOISE_LEVELS as NOISE_LEVELS
from robotol.design.noise import NoisePlan as NoisePlan
from robotol.design.noise import noise_plan as noise_plan

# isort: split
from robotol.design.iso_cube import CubePoses as CubePoses
from robotol.design.iso_cube import TestCube as TestCube
from robotol.design.iso_cube import largest_reachable_cube as largest_reachable_cube
from robotol.design.iso_cube import solve_cube_poses as solve_cube_poses
from robotol.design.resolution import Placement as Placement
from robotol.design.resolution import describe_placement as describe_placement
from robotol.design.resolution import duplicate_runs as duplicate_runs
from robotol.design.resolution import place_factors as place_factors
