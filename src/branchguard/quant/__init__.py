"""Post-training quantization: trained float model -> IntegerModel (engine ops)."""

from branchguard.quant.quantize import quantize_models

__all__ = ["quantize_models"]
