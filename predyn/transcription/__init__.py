"""Transcriptions: the continuous problem as a finite NLP (paper sec. 5)."""

from predyn.transcription.base import NLP, SymbolicTrajectory, Transcription
from predyn.transcription.hermite_simpson import HermiteSimpson

__all__ = ["NLP", "HermiteSimpson", "SymbolicTrajectory", "Transcription"]
