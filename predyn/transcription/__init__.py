"""Transcriptions: the continuous problem as a finite NLP (paper sec. 5)."""

from predyn.transcription.base import NLP, GuessProvider, SymbolicTrajectory, Transcription
from predyn.transcription.hermite_simpson import HermiteSimpson

__all__ = ["NLP", "GuessProvider", "HermiteSimpson", "SymbolicTrajectory", "Transcription"]
